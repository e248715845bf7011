#include "io/byte_cursor.hpp"

#include <algorithm>
#include <cstring>

#include "error/error.hpp"

namespace sspc::io {

std::string ByteCursor::where() const {
  return name_ + ": byte offset " + std::to_string(offset()) + ": ";
}

std::span<const std::uint8_t> ByteCursor::take(std::size_t n, const char* what) {
  if (n > remaining()) {
    throw Error(ErrorCode::Truncated,
                where() + what + " needs " + std::to_string(n) + " bytes, only " +
                    std::to_string(remaining()) + " present");
  }
  const auto out = bytes_.subspan(position_, n);
  position_ += n;
  return out;
}

std::string ByteCursor::fixed_string(std::size_t width, const char* what) {
  const auto raw = take(width, what);
  const auto end = std::find(raw.begin(), raw.end(), std::uint8_t{0});
  return std::string(raw.begin(), end);
}

void ByteAppender::fixed_string(const std::string& text, std::size_t width) {
  std::uint8_t* field = grow(width);  // zero-filled
  std::memcpy(field, text.data(), std::min(text.size(), width));
}

}  // namespace sspc::io
