#pragma once
// .sspc → point file, tile by tile: a tbb::parallel_pipeline reads and
// decodes the selected tiles in parallel (each tile's seeds in parallel
// too) and writes their points in tile and seed order, so memory holds a
// few tiles at a time and the output does not depend on the thread count.
// A query (tiles or a box) reads only the header, the index and the tiles
// it needs.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/attribute_selection.hpp"
#include "io/point_writer.hpp"
#include "io/region_filter.hpp"
#include "streaming/compressor.hpp"
#include "streaming/salvage.hpp"

namespace sspc::streaming {

struct QueryBox {
  std::array<double, 3> min{};  // closed: min <= p <= max on each axis
  std::array<double, 3> max{};
  // The same box as io/ takes it (io::region_contains, region hints).
  io::RegionBox region() const { return {min[0], min[1], min[2], max[0], max[1], max[2]}; }
};

struct DecompressOptions {
  std::string input;
  std::string output;
  int threads = 0;                         // 0: all cores
  std::optional<std::vector<std::size_t>> tiles;  // only these tiles
  std::optional<QueryBox> box;             // only the points inside
  // Decode the other tiles when one fails; and when the tile index is
  // unusable (a file cut short, a damaged footer or index), find the tiles
  // by scanning their frames and decode those that are whole
  // (streaming/salvage.hpp).
  bool skip_corrupt = false;
  // A salvaged file is damaged even when every frame came back, so by
  // default decompress_file throws Corrupted after writing the recovered
  // tiles' output, with salvage_summary() as its message: a caller that
  // looks only for errors (the command line: exit 1) does not take the
  // output for the whole file. Cleared, it returns the report instead, its
  // `salvage` set.
  bool fail_after_salvage = true;
  io::AttributeSelection attributes;       // which of the file's to give back: all by default
  // A density other than the one the encoder stored (DensityRequest,
  // tile_reading.hpp; checked_density). A tile decodes to the same points
  // whichever others are read. Attributes are decoded on the stored-density
  // points, as they were coded, and each point takes those of its nearest
  // stored-density point.
  DensityRequest density;
  ProgressSink progress;
  // Where the points go, given what a file writer would be opened with;
  // empty: io::open_point_writer(output, ...). A caller that wants the
  // points in memory hands over a writer that keeps them (`output` then
  // only names it in messages).
  std::function<std::unique_ptr<io::PointWriter>(const io::PointWriterOptions&)> open_writer;
};

struct SkippedTile {
  std::size_t tile = 0;
  std::string reason;
};

struct DecompressionReport {
  std::uint64_t points_out = 0;
  std::uint64_t seeds = 0;
  std::uint64_t tiles = 0;         // decoded
  std::uint64_t tiles_in_file = 0;
  std::uint64_t bytes_read = 0;    // tile frames read
  std::vector<SkippedTile> skipped;  // also the tiles asked for that a salvage did not recover
  // Set when the tile index was unusable and the tiles came from scanning
  // their frames: what was recovered and what was lost.
  std::optional<SalvageReport> salvage;
  std::vector<std::string> notes;  // what the output format changes (PointWriter::notes)
  double seconds = 0;
};

DecompressionReport decompress_file(const DecompressOptions& options);

// The tiles a query needs, ascending. Throws InvalidArgument naming the
// file for a tile number out of range or an inverted box.
std::vector<std::size_t> select_tiles(const std::string& file, std::size_t tile_count,
                                      const std::vector<std::array<double, 6>>& regions,
                                      const DecompressOptions& options);

}  // namespace sspc::streaming
