#include "streaming/tile_bucketer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "error/error.hpp"
#include "io/point_format.hpp"
#include "streaming/bucket_file.hpp"

namespace sspc::streaming {

namespace {

constexpr std::size_t kBlockPoints = 1 << 16;

bool is_finite_point(const double* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

struct Survey {
  std::uint64_t finite = 0;
  std::uint64_t dropped = 0;
  bool normals = false;
  std::array<double, 3> lo{};
  std::array<double, 3> hi{};
};

void validate(const BucketingOptions& options) {
  const std::string where = options.input.empty() ? std::string("bucketing") : options.input;
  if (options.input.empty())
    throw Error(ErrorCode::InvalidArgument, "bucketing: no input file given");
  if (options.target_points == 0)
    throw Error(ErrorCode::InvalidArgument, where + ": target points per tile must be at least 1");
  if (!std::isfinite(options.halo) || options.halo < 0)
    throw Error(ErrorCode::InvalidArgument, where + ": halo must be finite and not negative");
}

// Read 1: bounding box and counts, one block at a time.
Survey survey(const std::string& input) {
  auto reader = io::open_point_reader(input);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Survey s;
  s.normals = reader->has_normals();
  s.lo = {kInf, kInf, kInf};
  s.hi = {-kInf, -kInf, -kInf};
  io::PointBlock block;
  while (reader->read(block, kBlockPoints) > 0) {
    for (std::size_t i = 0; i < block.size(); ++i) {
      const double* p = &block.xyz[3 * i];
      if (!is_finite_point(p)) {
        ++s.dropped;
        continue;
      }
      ++s.finite;
      for (int a = 0; a < 3; ++a) {
        s.lo[a] = std::min(s.lo[a], p[a]);
        s.hi[a] = std::max(s.hi[a], p[a]);
      }
    }
  }
  if (s.finite == 0) s.lo = s.hi = {0, 0, 0};
  return s;
}

[[noreturn]] void changed(const std::string& input, const std::string& what) {
  throw Error(ErrorCode::Corrupted, input + ": input changed between the two reads: " + what);
}

bool inside(const Survey& s, const double* p) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < s.lo[a] || p[a] > s.hi[a]) return false;
  return true;
}

// Read 2: every finite point to its own bucket and to its halo buckets.
void distribute(const BucketingOptions& options, const Survey& s, const TileGrid& grid,
                const std::string& directory, std::vector<TileCounts>& counts) {
  auto reader = io::open_point_reader(options.input);
  if (reader->has_normals() != s.normals) changed(options.input, "normals appeared or vanished");
  BucketWriterSet writers(directory, grid.tile_count(), s.normals, options.buffer_budget);
  io::PointBlock block;
  std::vector<std::size_t> halo_tiles;
  std::uint64_t seen = 0;
  std::uint64_t index = 0;  // position in the file, for messages
  while (reader->read(block, kBlockPoints) > 0) {
    for (std::size_t i = 0; i < block.size(); ++i, ++index) {
      const double* p = &block.xyz[3 * i];
      if (!is_finite_point(p)) continue;
      if (++seen > s.finite || !inside(s, p))
        changed(options.input, "point " + std::to_string(index) + " is new or outside the first read's box");
      const float* n = s.normals ? &block.normals[3 * i] : nullptr;
      const std::size_t own = grid.tile_of(p[0], p[1]);
      writers.append(own, p, n, kOwnPoint);
      ++counts[own].own;
      grid.halo_tiles(p[0], p[1], options.halo, halo_tiles);
      for (std::size_t t : halo_tiles) {
        writers.append(t, p, n, kHaloPoint);
        ++counts[t].halo;
      }
    }
  }
  if (seen != s.finite)
    changed(options.input, std::to_string(seen) + " finite points, first read had " + std::to_string(s.finite));
  writers.finish();
}

}  // namespace

void TileBuckets::load(std::size_t tile, io::PointBlock& xyz_out,
                       std::vector<std::uint8_t>& is_halo) const {
  if (tile >= tile_count())
    throw Error(ErrorCode::InvalidArgument, dir_.path() + ": tile " + std::to_string(tile) +
                                                " out of range (" + std::to_string(tile_count()) + " tiles)");
  const TileCounts c = counts_[tile];
  read_bucket(bucket_path(dir_.path(), tile), normals_, c.own + c.halo, xyz_out, is_halo);
}

TileBuckets bucket_points(const BucketingOptions& options) {
  validate(options);
  // Made first so an unusable temporary directory fails before the long
  // read; removed by its destructor whatever throws below.
  ScratchDir dir(options.temp_dir, "sspc-buckets-");
  const Survey s = survey(options.input);
  TileGrid grid = [&] {
    try {
      return TileGrid::covering(s.lo, s.hi, s.finite, options.target_points);
    } catch (const Error& e) {
      throw Error(e.code(), options.input + ": " + e.what());
    }
  }();
  std::vector<TileCounts> counts(grid.tile_count());
  distribute(options, s, grid, dir.path(), counts);
  TileBuckets buckets(std::move(dir), grid);
  buckets.counts_ = std::move(counts);
  buckets.finite_points_ = s.finite;
  buckets.dropped_ = s.dropped;
  buckets.bbox_min_ = s.lo;
  buckets.bbox_max_ = s.hi;
  buckets.normals_ = s.normals;
  return buckets;
}

}  // namespace sspc::streaming
