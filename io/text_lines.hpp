#pragma once
// A text file's records are its lines, which cannot be found by their
// index without reading every line before them; a share of such a file
// (io/scene_share.hpp) is therefore a range of its bytes: the lines that
// start in it. A line starts at the first byte of the data (after any
// header) and after every "\n" ("\r\n" ends a line at its "\n"); so a
// line split by a cut belongs to the share its first byte lies in, and
// consecutive byte ranges give consecutive runs of whole lines.
#include <cstdint>
#include <string>

#include "error/error.hpp"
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

// The "\n" bytes in bytes [first, last) of `source` (last at most its
// size). Throws Io on a failed read.
std::uint64_t newlines_in(const ByteSource& source, std::uint64_t first, std::uint64_t last);

// The line a read of the whole of `source` ends at, one past its last (a
// last line without "\n" is a line), from `data_newlines`, the newlines in
// its bytes from `data_begin` on, which the processes reading its shares
// count each in its own: what a read of the whole file calls the line at
// its end. Throws Io on a failed read.
std::uint64_t end_line(const ByteSource& source, std::uint64_t data_begin, std::uint64_t data_newlines);

// What a text format's header declares of its record lines (ascii PLY's
// vertex count, ascii PCD's POINTS), and what its messages call a record.
struct DeclaredLines {
  std::uint64_t records = 0;
  std::string noun;
};

// The error a read of file `name` raises when its lines end, at line
// `line` (one past its last line), after `found` of the records `declared`
// says it holds. One function, so that a read of the whole file and the
// check of its shares' records summed over the processes of a job
// (streaming/bucketing_exchange.hpp) say the same.
Error lines_end_early(const std::string& name, std::uint64_t line, std::uint64_t found,
                      const DeclaredLines& declared);

}  // namespace sspc::io
