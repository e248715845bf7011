#pragma once
// Adaptive binary range coder: 32-bit range, 64-bit low with carry
// propagation (a pending 0xFF run absorbs a late carry), 16-bit probabilities.
//
// Stream layout: the big-endian digits of the number V with the fewest
// digits inside the final interval, without the always-zero leading byte
// and without the trailing zero bytes that this choice of V makes implicit
// (0 to 4). The decoder reads
// zeros past the end, so an empty sequence codes to zero bytes. Because the
// decoder can recompute how many zeros the encoder left implicit, it can tell
// exactly whether it consumed the stream, no more and no less.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/coding/bit_model.hpp"

namespace sspc::engine {

class RangeEncoder {
 public:
  void encode(bool bit, BitModel& model) {
    encode(bit, model.p_zero());
    model.update(bit);
  }

  // One decision with P(bit = 0) = p_zero / 2^16, p_zero in [1, 65535], for
  // callers that combine models into the probability themselves.
  void encode(bool bit, std::uint32_t p_zero) {
    const std::uint32_t bound = (range_ >> BitModel::kProbabilityBits) * p_zero;
    if (bit) {
      low_ += bound;
      range_ -= bound;
    } else {
      range_ = bound;
    }
    while (range_ < kTop) {
      range_ <<= 8;
      shift_low();
    }
  }

  // The low `count` bits of `value`, most significant first, each with
  // probability 1/2. count in [0, 64]; value must fit in count bits.
  void encode_raw_bits(std::uint64_t value, int count);

  // Ends the stream and returns it; the encoder is then ready for a new one.
  std::vector<std::uint8_t> finish();

  // Bytes settled so far; finish() adds the cached byte, any pending 0xFF
  // run and at most 4 bytes of V. Enough to watch a stream's growth.
  std::size_t emitted_bytes() const { return out_.size(); }

 private:
  static constexpr std::uint32_t kTop = 1u << 24;

  void shift_low() {
    // The top byte of low is final unless it is 0xFF and a carry may still
    // arrive; such bytes wait in pending_ff_.
    if (low_ < 0xFF000000u || low_ > 0xFFFFFFFFu) {
      flush_cache(static_cast<std::uint8_t>(low_ >> 32));
      cache_ = static_cast<std::uint8_t>(low_ >> 24);
    } else {
      ++pending_ff_;
    }
    low_ = (low_ & 0x00FFFFFFu) << 8;
  }
  void flush_cache(std::uint8_t carry);

  std::uint64_t low_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
  std::uint8_t cache_ = 0;
  // The initial cache is the leading byte of V, which is always zero.
  bool cache_is_leading_ = true;
  std::uint64_t pending_ff_ = 0;
  std::vector<std::uint8_t> out_;
};

class RangeDecoder {
 public:
  // `context` names the stream in error messages. The bytes must outlive the
  // decoder.
  RangeDecoder(std::span<const std::uint8_t> bytes, std::string context);

  bool decode(BitModel& model) {
    const bool bit = decode(model.p_zero());
    model.update(bit);
    return bit;
  }

  // Mirrors RangeEncoder::encode(bit, p_zero).
  bool decode(std::uint32_t p_zero) {
    const std::uint32_t bound = (range_ >> BitModel::kProbabilityBits) * p_zero;
    // Selects rather than branches: the decoded bit is unpredictable.
    const bool bit = code_ >= bound;
    code_ -= bound & (0u - static_cast<std::uint32_t>(bit));
    range_ = bit ? range_ - bound : bound;
    while (range_ < kTop) {
      range_ <<= 8;
      code_ = (code_ << 8) | next_byte();
    }
    return bit;
  }

  std::uint64_t decode_raw_bits(int count);

  // True when decoding needed bytes beyond the end of the stream (past the
  // zeros the encoder left implicit): the stream is truncated or corrupted.
  // It may be asked at any point, e.g. to stop a long loop early: on a
  // stream the encoder produced it is false before the last symbol too. A
  // truncated stream may instead decode to other symbols without
  // overrunning, which at_exact_end() or the caller's own checks must catch.
  bool overrun() const;
  // True when the decoded symbols consumed exactly the stream's bytes and
  // the decoder state is one the encoder can produce: what a caller checks
  // after its last symbol before trusting the result.
  bool at_exact_end() const;

  // Bytes consumed so far, for messages (may exceed the size on overrun).
  std::size_t position() const { return position_; }
  std::size_t size() const { return bytes_.size(); }
  const std::string& context() const { return context_; }
  // Throws Corrupted "<context>: <what> near byte <position>".
  [[noreturn]] void fail(const std::string& what) const;

 private:
  static constexpr std::uint32_t kTop = 1u << 24;

  std::uint32_t next_byte() {
    const std::size_t at = position_++;
    return at < bytes_.size() ? bytes_[at] : 0u;
  }
  std::uint32_t byte_at(std::size_t at) const {
    return at < bytes_.size() ? bytes_[at] : 0u;
  }
  std::size_t implicit_zero_bytes() const;

  std::span<const std::uint8_t> bytes_;
  std::size_t position_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
  std::uint32_t code_ = 0;
  // Set when raw bits decode to a value no encoder can produce.
  bool invalid_ = false;
  std::string context_;
};

}  // namespace sspc::engine
