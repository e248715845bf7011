#pragma once
// Little-endian fields in a byte buffer: ByteCursor reads them in order and
// never past the end (Truncated, naming the buffer and the byte offset);
// ByteAppender builds them. Offsets in messages are `base` + position, so a
// cursor over a header read from the middle of a file reports file offsets.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "io/byte_order.hpp"

namespace sspc::io {

class ByteCursor {
 public:
  ByteCursor(std::span<const std::uint8_t> bytes, std::string name,
             std::uint64_t base = 0)
      : bytes_(bytes), name_(std::move(name)), base_(base) {}

  template <class T>
  T get(const char* what) {
    T value = load_le<T>(take(sizeof(T), what).data());
    return value;
  }
  std::span<const std::uint8_t> take(std::size_t n, const char* what);
  // A fixed-width text field: the bytes up to the first NUL.
  std::string fixed_string(std::size_t width, const char* what);
  void seek(std::size_t position) { position_ = position; }

  std::size_t position() const { return position_; }
  std::size_t remaining() const {
    return position_ < bytes_.size() ? bytes_.size() - position_ : 0;
  }
  std::uint64_t offset() const { return base_ + position_; }
  const std::string& name() const { return name_; }
  // "<name>: byte offset <offset>: " for messages about the next field.
  std::string where() const;

 private:
  std::span<const std::uint8_t> bytes_;
  std::string name_;
  std::uint64_t base_;
  std::size_t position_ = 0;
};

class ByteAppender {
 public:
  // Room for a LAS header up front; it also keeps GCC 12 from warning
  // about the first tiny growths of the vector.
  ByteAppender() { bytes_.reserve(kInitialCapacity); }
  template <class T>
  void put(T value) {
    store_le<T>(grow(sizeof(T)), value);
  }
  void append(std::span<const std::uint8_t> bytes) {
    if (!bytes.empty()) std::memcpy(grow(bytes.size()), bytes.data(), bytes.size());
  }
  // `text` NUL-padded to `width` bytes; the caller checks it fits.
  void fixed_string(const std::string& text, std::size_t width);

  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  static constexpr std::size_t kInitialCapacity = 512;
  // The n bytes just added at the end.
  std::uint8_t* grow(std::size_t n) {
    bytes_.resize(bytes_.size() + n);
    return bytes_.data() + bytes_.size() - n;
  }

  std::vector<std::uint8_t> bytes_;
};

}  // namespace sspc::io
