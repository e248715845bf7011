#pragma once
// A scene read by several processes together, each its own share: the
// scene's records (its files in the canonical order, one after the other)
// cut into contiguous runs, one per process, so that the shares in process
// order are the scene in its order. A file is cut where its reader can
// start (PointReader::start_step): binary PLY and LAS at any record, LAZ
// at its chunks when they are of one size; text, PLY with lists and COPC
// only at their start, so such a file goes whole to one process.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/point_format.hpp"
#include "io/point_reader.hpp"

namespace sspc::io {

// Records [first, last) of one file.
struct RecordRange {
  std::uint64_t first = 0;
  std::uint64_t last = 0;
  std::uint64_t size() const { return last - first; }
  bool operator==(const RecordRange&) const = default;
};

// What the cut needs of a file: its declared records and start step.
struct FileExtent {
  std::uint64_t points = 0;
  std::uint64_t start_step = 0;
};

// Opens each file (in the order given) for its extent. Throws as
// open_point_reader.
std::vector<FileExtent> file_extents(const std::vector<std::string>& paths, const PointReaderOptions& options);

// Share `part` of `parts` (0 <= part < parts): one range per file. Cut
// number k lies at k x total / parts records, moved back to the nearest
// record its file can start at (the nearer end of a file that can only be
// read whole), so the shares are disjoint, cover every record, and follow
// each other in part order. A share may be empty.
std::vector<RecordRange> scene_share(const std::vector<FileExtent>& files, int part, int parts);

// Reads records [range.first, range.last) of `reader` (which has read
// nothing yet) and no other: point_count() is the range's size. Throws
// InvalidArgument when the reader cannot start at range.first.
std::unique_ptr<PointReader> read_range(std::unique_ptr<PointReader> reader, RecordRange range);

}  // namespace sspc::io
