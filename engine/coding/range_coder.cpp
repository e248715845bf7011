#include "engine/coding/range_coder.hpp"

#include <algorithm>
#include <utility>

#include "error/error.hpp"

namespace sspc::engine {
namespace {

constexpr int kRawChunkBits = 16;
constexpr int kWordBytes = 4;

// How many bytes of V the encoder writes at the end, given the low 32 bits
// of low and the range: the fewest k such that a multiple of 2^(32 - 8k)
// lies in [low, low + range). Encoder and decoder both call it, the decoder
// with the low it reconstructs from its code and the last bytes it read.
int flush_byte_count(std::uint32_t low, std::uint32_t range) {
  for (int k = 0; k < kWordBytes; ++k) {
    const std::uint32_t mask = 0xFFFFFFFFu >> (8 * k);
    const std::uint32_t round_up = (0u - low) & mask;
    if (round_up < range) return k;
  }
  return kWordBytes;
}

std::uint32_t round_up_distance(std::uint32_t low, int flush_bytes) {
  if (flush_bytes >= kWordBytes) return 0;
  const std::uint32_t mask = 0xFFFFFFFFu >> (8 * flush_bytes);
  return (0u - low) & mask;
}

}  // namespace

void RangeEncoder::flush_cache(std::uint8_t carry) {
  if (cache_is_leading_) {
    cache_is_leading_ = false;  // always 0 with no carry: the initial interval is below 2^32
  } else {
    out_.push_back(static_cast<std::uint8_t>(cache_ + carry));
  }
  for (; pending_ff_ > 0; --pending_ff_) {
    out_.push_back(static_cast<std::uint8_t>(0xFFu + carry));
  }
}

void RangeEncoder::encode_raw_bits(std::uint64_t value, int count) {
  if (count < 0 || count > 64 || (count < 64 && (value >> count) != 0)) {
    throw Error(ErrorCode::InvalidArgument,
                "range encoder: raw value does not fit in " +
                    std::to_string(count) + " bits");
  }
  while (count > 0) {
    const int chunk_bits = std::min(count, kRawChunkBits);
    count -= chunk_bits;
    const auto chunk = static_cast<std::uint32_t>(
        (value >> count) & ((std::uint64_t{1} << chunk_bits) - 1));
    range_ >>= chunk_bits;
    low_ += std::uint64_t{chunk} * range_;
    while (range_ < kTop) {
      range_ <<= 8;
      shift_low();
    }
  }
}

std::vector<std::uint8_t> RangeEncoder::finish() {
  const auto low32 = static_cast<std::uint32_t>(low_);
  const int flush_bytes = flush_byte_count(low32, range_);
  low_ += round_up_distance(low32, flush_bytes);
  // One shift settles the carry and pending bytes; each further one writes
  // one byte of V. The bytes after those are zero and stay implicit.
  for (int i = 0; i <= flush_bytes; ++i) shift_low();
  std::vector<std::uint8_t> out = std::move(out_);
  *this = RangeEncoder{};
  return out;
}

RangeDecoder::RangeDecoder(std::span<const std::uint8_t> bytes,
                           std::string context)
    : bytes_(bytes), context_(std::move(context)) {
  for (int i = 0; i < kWordBytes; ++i) code_ = (code_ << 8) | next_byte();
}

std::uint64_t RangeDecoder::decode_raw_bits(int count) {
  if (count < 0 || count > 64) {
    throw Error(ErrorCode::InvalidArgument,
                context_ + ": cannot decode " + std::to_string(count) +
                    " raw bits");
  }
  std::uint64_t value = 0;
  while (count > 0) {
    const int chunk_bits = std::min(count, kRawChunkBits);
    count -= chunk_bits;
    range_ >>= chunk_bits;
    std::uint32_t chunk = code_ / range_;
    const std::uint32_t chunk_limit = (1u << chunk_bits) - 1;
    if (chunk > chunk_limit) {
      // Only a corrupted stream lands in the rounding slack of the range.
      chunk = chunk_limit;
      invalid_ = true;
    }
    code_ -= chunk * range_;
    while (range_ < kTop) {
      range_ <<= 8;
      code_ = (code_ << 8) | next_byte();
    }
    value = (value << chunk_bits) | chunk;
  }
  return value;
}

std::size_t RangeDecoder::implicit_zero_bytes() const {
  // The last four bytes read hold V modulo 2^32 at the current scale, and
  // code = V - low, which gives back the encoder's low modulo 2^32.
  std::uint32_t window = 0;
  for (std::size_t i = kWordBytes; i > 0; --i) {
    window = (window << 8) | byte_at(position_ - i);
  }
  const std::uint32_t low = window - code_;
  return static_cast<std::size_t>(kWordBytes - flush_byte_count(low, range_));
}

bool RangeDecoder::overrun() const {
  return position_ > bytes_.size() + implicit_zero_bytes();
}

bool RangeDecoder::at_exact_end() const {
  return !invalid_ && code_ < range_ &&
         position_ == bytes_.size() + implicit_zero_bytes();
}

void RangeDecoder::fail(const std::string& what) const {
  throw Error(ErrorCode::Corrupted, context_ + ": " + what + " near byte " +
                                        std::to_string(position_));
}

}  // namespace sspc::engine
