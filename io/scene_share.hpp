#pragma once
// A scene read by several processes together, each its own share: the
// scene (its files in the canonical order, one after the other) cut into
// contiguous runs, one per process, so that the shares in process order
// are the scene in its order. A file is measured in records, or, when its
// records are lines whose count is not known without reading them all
// (XYZ and CSV text, ascii PLY and PCD), in bytes of its data; the cuts
// fall at even numbers of records (a text file's estimated from the lines
// in a sample of its bytes) and are moved to where the file's reader can start
// (PointReader::start_step, chunk_starts, text_bytes): binary PLY, binary
// PCD and LAS at any record, LAZ and COPC at their chunks, text at any
// byte (its share then holds the lines that start in its bytes,
// io/text_lines.hpp); binary PLY with lists only at its start, so such a
// file goes whole to one process.
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/point_format.hpp"
#include "io/point_reader.hpp"

namespace sspc::io {

// Records [first, last) of one file; of a file cut by bytes
// (FileExtent::by_bytes), the records whose lines start in bytes
// [first, last) of its data.
struct RecordRange {
  std::uint64_t first = 0;
  std::uint64_t last = 0;
  // Of a file cut by bytes, the most records read: the share whose lines
  // run past the count its file declares stops where a read of the whole
  // file stops (streaming/bucketing_exchange.hpp).
  std::uint64_t most = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t size() const { return last - first; }
  bool operator==(const RecordRange&) const = default;
};

// What the cut needs of a file: its length (declared records, or the
// bytes of its data when by_bytes) and where a read can start in it.
struct FileExtent {
  std::uint64_t length = 0;
  std::uint64_t start_step = 0;             // records: at its multiples
  std::vector<std::uint64_t> chunk_starts;  // records, without a step: at these
  bool by_bytes = false;                    // at any byte
  // by_bytes: its records as estimated, which weigh it against the other
  // files (a byte of text is not a record); 0: its length.
  std::uint64_t estimated_records = 0;
  // by_bytes: what its header declares of its lines (PointReader::declared_lines).
  std::optional<DeclaredLines> declared = std::nullopt;
};

// Opens each file (in the order given) for its extent, a text file without
// counting its points: its records are estimated from the newlines in four
// windows of 16 KiB spread over its data. Throws as open_point_reader.
std::vector<FileExtent> file_extents(const std::vector<std::string>& paths, const PointReaderOptions& options);

// Share `part` of `parts` (0 <= part < parts): one range per file. Cut
// number k lies at k x total / parts records (in a file cut by bytes, the
// byte as far into it as the record into its estimated records), moved
// back to the nearest place its file can start at (the nearer end of a
// file that can only be read whole), so the shares are disjoint, cover
// every record, and follow each other in part order. A share may be
// empty.
std::vector<RecordRange> scene_share(const std::vector<FileExtent>& files, int part, int parts);

// Reads records [range.first, range.last) of `reader` (which has read
// nothing yet) and no other: point_count() is the range's size; of a
// reader cut by bytes (text_bytes() > 0), the records whose lines start in
// those bytes of its data: point_count() is then 0, not known before the
// read. Throws InvalidArgument when the reader cannot start at
// range.first.
std::unique_ptr<PointReader> read_range(std::unique_ptr<PointReader> reader, RecordRange range);

// `inner`, adding to `records` the records each read hands on: placed
// before a crop, the records of a share as its file holds them. `records`
// outlives the reader.
std::unique_ptr<PointReader> count_records(std::unique_ptr<PointReader> inner, std::uint64_t& records);

}  // namespace sspc::io
