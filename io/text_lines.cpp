#include "io/text_lines.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace sspc::io {

std::uint64_t line_start_at_or_after(const ByteSource& source, std::uint64_t data_begin, std::uint64_t offset) {
  const std::uint64_t size = source.size();
  if (offset <= data_begin) return std::min(data_begin, size);
  if (offset >= size) return size;
  // A line starts at `offset` when the byte before it ends a line: look for
  // the first "\n" from there on.
  std::array<std::uint8_t, 1 << 16> buffer;
  for (std::uint64_t at = offset - 1; at < size;) {
    const std::size_t got = source.read_at(at, buffer);
    if (got == 0) break;
    const void* newline = std::memchr(buffer.data(), '\n', got);
    if (newline) return at + static_cast<std::uint64_t>(static_cast<const std::uint8_t*>(newline) - buffer.data()) + 1;
    at += got;
  }
  return size;
}

LineSpan lines_starting_in(const ByteSource& source, std::uint64_t data_begin, std::uint64_t first,
                           std::uint64_t last) {
  return {line_start_at_or_after(source, data_begin, data_begin + first),
          line_start_at_or_after(source, data_begin, data_begin + last)};
}

}  // namespace sspc::io
