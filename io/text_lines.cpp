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

std::uint64_t newlines_in(const ByteSource& source, std::uint64_t first, std::uint64_t last) {
  std::array<std::uint8_t, 1 << 16> buffer;
  std::uint64_t newlines = 0;
  for (std::uint64_t at = first; at < last;) {
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), last - at));
    const std::size_t got = source.read_at(at, std::span(buffer.data(), want));
    if (got == 0) break;
    newlines += static_cast<std::uint64_t>(std::count(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(got), '\n'));
    at += got;
  }
  return newlines;
}

std::uint64_t end_line(const ByteSource& source, std::uint64_t data_begin, std::uint64_t data_newlines) {
  const std::uint64_t size = source.size();
  std::array<std::uint8_t, 1> last{'\n'};
  if (size > 0 && source.read_at(size - 1, last) != 1) last[0] = '\n';
  return 1 + newlines_in(source, 0, std::min(data_begin, size)) + data_newlines + (last[0] != '\n' ? 1 : 0);
}

Error lines_end_early(const std::string& name, std::uint64_t line, std::uint64_t found,
                      const DeclaredLines& declared) {
  return Error(ErrorCode::Truncated, name + ": line " + std::to_string(line) + ": file ends after " +
                                         std::to_string(found) + " of " + std::to_string(declared.records) + " " +
                                         declared.noun);
}

}  // namespace sspc::io
