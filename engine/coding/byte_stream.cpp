#include "engine/coding/byte_stream.hpp"

#include <bit>
#include <utility>

#include "error/error.hpp"

namespace sspc::engine {
namespace {

constexpr int kMaxVarintBytes = 10;

std::uint64_t zigzag_encode(std::int64_t value) {
  const auto bits = static_cast<std::uint64_t>(value);
  return (bits << 1) ^ (value < 0 ? ~std::uint64_t{0} : std::uint64_t{0});
}

std::int64_t zigzag_decode(std::uint64_t value) {
  const std::uint64_t magnitude = value >> 1;
  return static_cast<std::int64_t>((value & 1) ? ~magnitude : magnitude);
}

}  // namespace

void ByteWriter::write_le(std::uint64_t value, int byte_count) {
  for (int i = 0; i < byte_count; ++i) {
    bytes_.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
  }
}

void ByteWriter::write_u8(std::uint8_t value) { bytes_.push_back(value); }
void ByteWriter::write_u16(std::uint16_t value) { write_le(value, 2); }
void ByteWriter::write_u32(std::uint32_t value) { write_le(value, 4); }
void ByteWriter::write_u64(std::uint64_t value) { write_le(value, 8); }

void ByteWriter::write_f32(float value) {
  write_u32(std::bit_cast<std::uint32_t>(value));
}

void ByteWriter::write_f64(double value) {
  write_u64(std::bit_cast<std::uint64_t>(value));
}

void ByteWriter::write_varint(std::uint64_t value) {
  while (value >= 0x80) {
    bytes_.push_back(static_cast<std::uint8_t>(value | 0x80));
    value >>= 7;
  }
  bytes_.push_back(static_cast<std::uint8_t>(value));
}

void ByteWriter::write_signed_varint(std::int64_t value) {
  write_varint(zigzag_encode(value));
}

void ByteWriter::write_bytes(std::span<const std::uint8_t> bytes) {
  bytes_.insert(bytes_.end(), bytes.begin(), bytes.end());
}

std::vector<std::uint8_t> ByteWriter::take() {
  std::vector<std::uint8_t> out = std::move(bytes_);
  bytes_.clear();
  return out;
}

ByteReader::ByteReader(std::span<const std::uint8_t> bytes, std::string context)
    : bytes_(bytes), context_(std::move(context)) {}

void ByteReader::require(std::size_t count) const {
  if (count > remaining()) {
    throw Error(ErrorCode::Truncated,
                context_ + ": needs " + std::to_string(count) +
                    " bytes at offset " + std::to_string(offset_) + ", " +
                    std::to_string(remaining()) + " left");
  }
}

std::uint64_t ByteReader::read_le(int byte_count) {
  require(static_cast<std::size_t>(byte_count));
  std::uint64_t value = 0;
  for (int i = 0; i < byte_count; ++i) {
    value |= std::uint64_t{bytes_[offset_ + i]} << (8 * i);
  }
  offset_ += static_cast<std::size_t>(byte_count);
  return value;
}

std::uint8_t ByteReader::read_u8() {
  return static_cast<std::uint8_t>(read_le(1));
}
std::uint16_t ByteReader::read_u16() {
  return static_cast<std::uint16_t>(read_le(2));
}
std::uint32_t ByteReader::read_u32() {
  return static_cast<std::uint32_t>(read_le(4));
}
std::uint64_t ByteReader::read_u64() { return read_le(8); }

float ByteReader::read_f32() { return std::bit_cast<float>(read_u32()); }
double ByteReader::read_f64() { return std::bit_cast<double>(read_u64()); }

std::uint64_t ByteReader::read_varint() {
  // Parsed on a local cursor so that a failure leaves offset_ untouched.
  const std::size_t start = offset_;
  std::uint64_t value = 0;
  for (int i = 0; i < kMaxVarintBytes; ++i) {
    const std::size_t at = start + static_cast<std::size_t>(i);
    if (at >= bytes_.size()) {
      throw Error(ErrorCode::Truncated,
                  context_ + ": needs 1 bytes at offset " + std::to_string(at) +
                      ", 0 left (varint started at offset " +
                      std::to_string(start) + ")");
    }
    const std::uint8_t byte = bytes_[at];
    const std::uint64_t payload = byte & 0x7F;
    if (i == kMaxVarintBytes - 1 && payload > 1) {
      throw Error(ErrorCode::Corrupted, context_ + ": varint at offset " +
                                            std::to_string(start) +
                                            " overflows 64 bits");
    }
    value |= payload << (7 * i);
    if ((byte & 0x80) == 0) {
      if (byte == 0 && i > 0) {
        throw Error(ErrorCode::Corrupted,
                    context_ + ": varint at offset " + std::to_string(start) +
                        " is not in its shortest form");
      }
      offset_ = at + 1;
      return value;
    }
  }
  throw Error(ErrorCode::Corrupted, context_ + ": varint at offset " +
                                        std::to_string(start) +
                                        " is longer than 10 bytes");
}

std::int64_t ByteReader::read_signed_varint() {
  return zigzag_decode(read_varint());
}

std::uint64_t ByteReader::read_count(std::uint64_t max, const char* what) {
  const std::size_t start = offset_;
  const std::uint64_t value = read_varint();
  if (value > max) {
    offset_ = start;
    throw Error(ErrorCode::LimitExceeded,
                context_ + ": " + what + " at offset " + std::to_string(start) +
                    " is " + std::to_string(value) + ", over the limit of " +
                    std::to_string(max));
  }
  return value;
}

std::span<const std::uint8_t> ByteReader::read_bytes(std::size_t count) {
  require(count);
  const auto view = bytes_.subspan(offset_, count);
  offset_ += count;
  return view;
}

void ByteReader::expect_end() const {
  if (remaining() != 0) {
    throw Error(ErrorCode::Corrupted,
                context_ + ": " + std::to_string(remaining()) +
                    " unexpected bytes left at offset " +
                    std::to_string(offset_));
  }
}

}  // namespace sspc::engine
