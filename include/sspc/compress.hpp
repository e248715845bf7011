#pragma once
// Compression: point files to an .sspc file, out of core, or points in
// memory to an .sspc file or its bytes.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sspc/error.hpp"
#include "sspc/points.hpp"
#include "sspc/progress.hpp"

namespace sspc {

// The command line's `sspc compress` options; unset ones take its defaults.
struct CompressSettings {
  std::optional<double> error;      // accuracy asked for, file units (default: the measured noise)
  std::optional<double> max_error;  // every input point within this of the output
  std::optional<double> radius;     // patch radius R, in every tile
  int bins = 16;
  std::optional<int> atoms;
  std::optional<int> sparsity;
  std::optional<int> dictionary_bits;  // atom sample precision, 2..16 (default: chosen, 3..7)
  std::optional<int> min_neighbors;
  bool flat_radius = false;
  bool surface_radius = false;  // one-tile files: R as wide as the surface allows at the error
  bool grow_dictionary = false;
  bool keep_points = false;  // every input point once, every attribute exact
  // Which attributes to keep: all (unset), none (empty), or these names.
  std::optional<std::vector<std::string>> attributes;
  std::map<std::string, double> attribute_steps;  // continuous ones, by name
  std::optional<Box> crop;                         // only the input points inside
  int threads = 0;                                 // 0: all cores
  std::uint64_t memory_budget = 0;                 // bytes; 0: 1 GiB
  std::uint64_t tile_points = 0;                   // 0: from the memory budget
  // Where bucket files (and, from memory, the points' spool) go; empty:
  // the output's directory, or $TMPDIR (else /tmp) for bytes.
  std::string temp_dir;
  ProgressCallback progress;  // may be empty
};

struct CompressSummary {
  std::uint64_t points_in = 0;
  std::uint64_t bytes = 0;  // of the .sspc file
  std::uint64_t tiles = 0;
  std::uint64_t seeds = 0;
  std::uint64_t direct_points = 0;  // coded directly where patches miss
  std::uint64_t dropped_non_finite = 0;
  double radius = 0;
  double target_error = 0;
  std::vector<std::string> attributes;      // kept
  std::vector<std::string> dropped_fields;  // what the input had that is not kept
  double seconds = 0;
};

// One point file, or several read as one scene (any order gives the same
// bytes), to `output`. Exactly `sspc compress inputs... -o output`.
CompressSummary compress_file(const std::vector<std::string>& inputs, const std::string& output,
                              const CompressSettings& settings = {});

// Points in memory to `output`. The points are spooled once, a block at a
// time, into a binary PLY of doubles in a scratch directory under
// settings.temp_dir (removed before returning), which the out-of-core
// compressor then reads: the result is the bytes `sspc compress` makes of
// that PLY, and memory stays flat.
CompressSummary compress(const PointsView& points, const std::string& output,
                         const CompressSettings& settings = {});
// The same, returning the file's bytes.
std::vector<std::uint8_t> compress(const PointsView& points, const CompressSettings& settings = {},
                                   CompressSummary* summary = nullptr);

}  // namespace sspc
