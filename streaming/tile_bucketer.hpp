#pragma once
// Pass 1 of the out-of-core pipeline: spatial bucketing of a cloud that need
// not fit in memory. Two streaming reads of the input: the first finds the
// bounding box and the finite point count, which size a TileGrid; the second
// appends each point to the bucket file of the tile owning it and, flagged as
// halo, to the bucket of every other tile whose box grown by `halo` contains
// it, so each tile can later be coded alone with full patches at its border.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "io/point_block.hpp"
#include "streaming/scratch_dir.hpp"
#include "streaming/tile_grid.hpp"

namespace sspc::streaming {

struct BucketingOptions {
  std::string input;             // PLY file
  std::string temp_dir;          // parent of the bucket directory
  std::uint64_t target_points = 0;  // average own points per tile wanted
  double halo = 0;               // patch radius R, in x-y
  std::size_t buffer_budget = std::size_t{16} << 20;  // bytes, all tiles together
};

struct TileCounts {
  std::uint64_t own = 0;
  std::uint64_t halo = 0;
};

// The buckets of one input. Owns the bucket directory and removes it when
// destroyed.
class TileBuckets {
 public:
  TileBuckets(TileBuckets&&) noexcept = default;
  TileBuckets& operator=(TileBuckets&&) noexcept = default;

  std::size_t tile_count() const { return grid_.tile_count(); }
  const TileGrid& grid() const { return grid_; }
  TileBox tile_box(std::size_t tile) const { return grid_.box(tile); }
  TileCounts counts(std::size_t tile) const { return counts_.at(tile); }
  std::uint64_t point_count() const { return finite_points_; }  // finite, each once
  std::uint64_t dropped_non_finite() const { return dropped_; }
  const std::array<double, 3>& bbox_min() const { return bbox_min_; }
  const std::array<double, 3>& bbox_max() const { return bbox_max_; }
  bool has_normals() const { return normals_; }
  const std::string& directory() const { return dir_.path(); }

  // Reads tile `tile`'s bucket back in input order: own and halo points
  // interleaved, is_halo[i] telling which. Throws InvalidArgument for a tile
  // out of range, Io/Corrupted/Truncated naming the bucket file otherwise.
  void load(std::size_t tile, io::PointBlock& xyz_out, std::vector<std::uint8_t>& is_halo) const;

 private:
  friend TileBuckets bucket_points(const BucketingOptions& options);
  TileBuckets(ScratchDir dir, TileGrid grid) : dir_(std::move(dir)), grid_(grid) {}

  ScratchDir dir_;
  TileGrid grid_;
  std::vector<TileCounts> counts_;
  std::uint64_t finite_points_ = 0;
  std::uint64_t dropped_ = 0;
  std::array<double, 3> bbox_min_{};
  std::array<double, 3> bbox_max_{};
  bool normals_ = false;
};

// Throws InvalidArgument for unusable options (target_points 0, negative or
// non-finite halo, empty paths); Io when the temporary directory cannot be
// made or a bucket file cannot be written; the reader's errors for a bad
// input; Corrupted when the input changes between the two reads. Every
// message names the file. The bucket directory is removed on any error.
TileBuckets bucket_points(const BucketingOptions& options);

}  // namespace sspc::streaming
