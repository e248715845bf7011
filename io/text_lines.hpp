#pragma once
// A text file's records are its lines, which cannot be found by their
// index without reading every line before them; a share of such a file
// (io/scene_share.hpp) is therefore a range of its bytes: the lines that
// start in it. A line starts at the first byte of the data (after any
// header) and after every "\n" ("\r\n" ends a line at its "\n"); so a
// line split by a cut belongs to the share its first byte lies in, and
// consecutive byte ranges give consecutive runs of whole lines.
#include <cstdint>

#include "io/byte_source.hpp"

namespace sspc::io {

// Where the lines of a share lie: bytes [begin, end) of the file, each a
// line start (or the end of the file).
struct LineSpan {
  std::uint64_t begin = 0;
  std::uint64_t end = 0;
  bool operator==(const LineSpan&) const = default;
};

// The first line start at or after byte `offset` of `source`, whose data
// (its lines) begin at byte `data_begin`: `data_begin` itself for an offset
// at or before it, the size of the source when no line starts after the
// offset. Throws Io on a failed read.
std::uint64_t line_start_at_or_after(const ByteSource& source, std::uint64_t data_begin, std::uint64_t offset);

// The lines that start in bytes [first, last) of the data (offsets from
// `data_begin`; first <= last).
LineSpan lines_starting_in(const ByteSource& source, std::uint64_t data_begin, std::uint64_t first,
                           std::uint64_t last);

}  // namespace sspc::io
