#pragma once
// Little-endian byte serialisation for the side information of a tile
// (headers, counts, floats) next to the range-coded streams. The reader
// never trusts its input: every read checks the bytes left first and a
// failed read leaves the position unchanged.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sspc::engine {

class ByteWriter {
 public:
  void write_u8(std::uint8_t value);
  void write_u16(std::uint16_t value);
  void write_u32(std::uint32_t value);
  void write_u64(std::uint64_t value);
  // IEEE 754 bit patterns, so NaN payloads and -0.0 survive.
  void write_f32(float value);
  void write_f64(double value);
  // Unsigned LEB128, 1 to 10 bytes, always the shortest form.
  void write_varint(std::uint64_t value);
  // Zigzag mapping (0, -1, 1, -2, ... -> 0, 1, 2, 3, ...) then LEB128.
  void write_signed_varint(std::int64_t value);
  void write_bytes(std::span<const std::uint8_t> bytes);

  std::size_t size() const { return bytes_.size(); }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  // Hands the buffer over; the writer is empty afterwards.
  std::vector<std::uint8_t> take();

 private:
  void write_le(std::uint64_t value, int byte_count);

  std::vector<std::uint8_t> bytes_;
};

class ByteReader {
 public:
  // `context` names the stream in error messages, e.g. "tile 3 frames stream".
  ByteReader(std::span<const std::uint8_t> bytes, std::string context);

  std::uint8_t read_u8();
  std::uint16_t read_u16();
  std::uint32_t read_u32();
  std::uint64_t read_u64();
  float read_f32();
  double read_f64();
  std::uint64_t read_varint();
  std::int64_t read_signed_varint();
  // A varint that declares a count or size: LimitExceeded when over `max`,
  // so the caller can allocate from it safely. `what` names it in messages.
  std::uint64_t read_count(std::uint64_t max, const char* what);
  // A view into the underlying bytes (no copy); valid as long as they are.
  std::span<const std::uint8_t> read_bytes(std::size_t count);

  std::size_t offset() const { return offset_; }
  std::size_t remaining() const { return bytes_.size() - offset_; }
  const std::string& context() const { return context_; }
  // Corrupted when bytes are left over.
  void expect_end() const;

 private:
  void require(std::size_t count) const;
  std::uint64_t read_le(int byte_count);

  std::span<const std::uint8_t> bytes_;
  std::size_t offset_ = 0;
  std::string context_;
};

}  // namespace sspc::engine
