#include "streaming/tile_bucketer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "error/error.hpp"
#include "io/point_format.hpp"
#include "io/source_metadata.hpp"
#include "streaming/bucket_file.hpp"

namespace sspc::streaming {

namespace {

constexpr std::size_t kBlockPoints = 1 << 16;

bool is_finite_point(const double* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

std::unique_ptr<io::PointReader> open_input(const std::string& path) {
  return io::open_point_reader(path);
}

struct Survey {
  std::uint64_t finite = 0;
  std::uint64_t dropped = 0;
  bool normals = false;
  std::array<double, 3> lo{};
  std::array<double, 3> hi{};
  io::PointBlock probe;
  io::SourceMetadata metadata;
  // Every finite point, while they number at most one tile's worth: a cloud
  // that fits one tile is then coded from memory, with no more reads.
  io::PointBlock resident;
  bool resident_complete = true;
};

void validate(const BucketingOptions& options) {
  const std::string where = options.input.empty() ? std::string("bucketing") : options.input;
  if (options.input.empty())
    throw Error(ErrorCode::InvalidArgument, "bucketing: no input file given");
  if (options.target_points == 0)
    throw Error(ErrorCode::InvalidArgument, where + ": target points per tile must be at least 1");
  if (!options.halo_for)
    throw Error(ErrorCode::InvalidArgument, where + ": no function to choose the halo width");
}

// Appends the finite points of `block` to `out` until it holds `limit`; a
// block without non-finite points goes in whole.
void keep_prefix(const io::PointBlock& block, std::size_t finite, std::size_t limit, io::PointBlock& out) {
  if (out.size() >= limit) return;
  if (finite == block.size() && out.size() + finite <= limit) {
    out.xyz.insert(out.xyz.end(), block.xyz.begin(), block.xyz.end());
    out.normals.insert(out.normals.end(), block.normals.begin(), block.normals.end());
    return;
  }
  for (std::size_t i = 0; i < block.size() && out.size() < limit; ++i)
    if (is_finite_point(&block.xyz[3 * i])) out.append(block, i);
}

// Read 1: bounding box, counts and the probe, one block at a time.
Survey survey(const std::string& input, std::size_t probe_points, std::uint64_t resident_points) {
  auto reader = open_input(input);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Survey s;
  s.normals = reader->has_normals();
  s.metadata = reader->metadata();
  // Readers check the declared count against the file size, so it is safe
  // to size from; both blocks are prefixes of the input.
  const auto expected = [&](std::uint64_t limit) { return static_cast<std::size_t>(std::min(reader->point_count(), limit)); };
  s.resident.xyz.reserve(3 * expected(resident_points));
  if (s.normals) s.resident.normals.reserve(3 * expected(resident_points));
  s.lo = {kInf, kInf, kInf};
  s.hi = {-kInf, -kInf, -kInf};
  io::PointBlock block;
  while (reader->read(block, kBlockPoints) > 0) {
    std::size_t finite_in_block = 0;
    for (std::size_t i = 0; i < block.size(); ++i) {
      const double* p = &block.xyz[3 * i];
      if (!is_finite_point(p)) continue;
      ++finite_in_block;
      for (int a = 0; a < 3; ++a) {
        s.lo[a] = std::min(s.lo[a], p[a]);
        s.hi[a] = std::max(s.hi[a], p[a]);
      }
    }
    s.finite += finite_in_block;
    s.dropped += block.size() - finite_in_block;
    if (s.resident_complete && s.resident.size() + finite_in_block <= resident_points) {
      keep_prefix(block, finite_in_block, resident_points, s.resident);
      continue;
    }
    if (s.resident_complete) {
      // Too many for one tile: the probe is what the resident block began
      // with, and the rest of it goes.
      s.resident_complete = false;
      keep_prefix(s.resident, s.resident.size(), probe_points, s.probe);
      io::PointBlock().xyz.swap(s.resident.xyz);
      io::PointBlock().normals.swap(s.resident.normals);
    }
    keep_prefix(block, finite_in_block, probe_points, s.probe);
  }
  if (s.finite == 0) s.lo = s.hi = {0, 0, 0};
  return s;
}

double choose_halo(const BucketingOptions& options, const io::PointBlock& probe) {
  const double halo = options.halo_for(probe);
  if (!std::isfinite(halo) || halo < 0)
    throw Error(ErrorCode::InvalidArgument, options.input + ": halo width " + std::to_string(halo) +
                                                " chosen from the probe is not finite and non-negative");
  return halo;
}

[[noreturn]] void changed(const std::string& input, const std::string& what) {
  throw Error(ErrorCode::Corrupted, input + ": input changed between reads: " + what);
}

bool inside(const Survey& s, const double* p) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < s.lo[a] || p[a] > s.hi[a]) return false;
  return true;
}

// Reads 2 and 3: visits every finite point with its normal (or nullptr),
// checking that they are the points the survey saw.
template <class Visit>
void reread(const std::string& input, const Survey& s, Visit&& visit) {
  auto reader = open_input(input);
  if (reader->has_normals() != s.normals) changed(input, "normals appeared or vanished");
  io::PointBlock block;
  std::uint64_t seen = 0;
  std::uint64_t index = 0;  // position in the file, for messages
  while (reader->read(block, kBlockPoints) > 0) {
    for (std::size_t i = 0; i < block.size(); ++i, ++index) {
      const double* p = &block.xyz[3 * i];
      if (!is_finite_point(p)) continue;
      if (++seen > s.finite || !inside(s, p))
        changed(input, "point " + std::to_string(index) + " is new or outside the first read's box");
      visit(p, s.normals ? &block.normals[3 * i] : nullptr);
    }
  }
  if (seen != s.finite)
    changed(input, std::to_string(seen) + " finite points, first read had " + std::to_string(s.finite));
}

// Read 2: the population of every fine cell.
std::vector<std::uint64_t> count_cells(const std::string& input, const Survey& s, const CellGrid& cells) {
  std::vector<std::uint64_t> counts(cells.cell_count(), 0);
  reread(input, s, [&](const double* p, const float*) { ++counts[cells.cell_of(p[0], p[1])]; });
  return counts;
}

// Read 3: every finite point to its own bucket and to its halo buckets.
std::vector<TileCounts> distribute(const BucketingOptions& options, const Survey& s,
                                   const TileLayout& layout, double halo, const std::string& directory) {
  std::vector<std::array<double, 3>> bases(layout.tile_count());
  for (std::size_t t = 0; t < bases.size(); ++t) bases[t] = layout.box(t).min;
  BucketWriterSet writers(directory, std::move(bases), s.normals, options.buffer_budget);
  std::vector<TileCounts> counts(layout.tile_count());
  std::vector<std::size_t> halo_tiles;
  reread(options.input, s, [&](const double* p, const float* n) {
    const std::size_t own = layout.tile_of(p[0], p[1]);
    writers.append(own, BucketKind::Own, p, n);
    ++counts[own].own;
    layout.halo_tiles(p[0], p[1], halo, halo_tiles);
    for (std::size_t t : halo_tiles) {
      writers.append(t, BucketKind::Halo, p, n);
      ++counts[t].halo;
    }
  });
  writers.finish();
  return counts;
}

}  // namespace

void TileBuckets::check_loadable(std::size_t tile) const {
  if (tile >= tile_count())
    throw Error(ErrorCode::InvalidArgument, dir_.path() + ": tile " + std::to_string(tile) +
                                                " out of range (" + std::to_string(tile_count()) + " tiles)");
  if (handed_over_) throw Error(ErrorCode::Internal, "the in-memory tile was already handed over");
}

void TileBuckets::hand_over(std::size_t tile, io::PointBlock& out) {
  check_loadable(tile);
  if (!in_memory_) return load(tile, out);
  out = std::move(resident_);
  handed_over_ = true;
}

void TileBuckets::load(std::size_t tile, io::PointBlock& out) const {
  check_loadable(tile);
  if (in_memory_) {
    out = resident_;
    return;
  }
  const TileCounts c = counts_[tile];
  const std::array<double, 3> base = layout_.box(tile).min;
  out.clear();
  read_bucket(bucket_path(dir_.path(), tile, BucketKind::Own), base, normals_, c.own, out);
  read_bucket(bucket_path(dir_.path(), tile, BucketKind::Halo), base, normals_, c.halo, out);
}

TileBuckets bucket_points(const BucketingOptions& options) {
  validate(options);
  // Made first so an unusable temporary directory fails before the long
  // reads; removed by its destructor whatever throws below.
  ScratchDir dir(options.temp_dir, "sspc-buckets-");
  Survey s = survey(options.input, options.probe_points, options.target_points);
  const bool one_tile = s.resident_complete;
  // One tile has no neighbours to take a halo from.
  const double halo = one_tile ? 0.0 : choose_halo(options, s.probe);
  // One tile needs one cell: cells as wide as the whole extent.
  const double cell_width = one_tile ? std::max(s.hi[0] - s.lo[0], s.hi[1] - s.lo[1]) : halo;
  const CellGrid cells(s.lo, s.hi, cell_width);
  std::vector<std::uint64_t> cell_counts(cells.cell_count(), 0);
  if (!one_tile) cell_counts = count_cells(options.input, s, cells);
  TileLayout layout = TileLayout::balanced(cells, cell_counts, options.target_points);
  std::vector<TileCounts> counts{TileCounts{s.finite, 0}};
  if (!one_tile) counts = distribute(options, s, layout, halo, dir.path());
  TileBuckets buckets(std::move(dir), std::move(layout));
  buckets.resident_ = std::move(s.resident);
  buckets.in_memory_ = one_tile;
  buckets.counts_ = std::move(counts);
  buckets.finite_points_ = s.finite;
  buckets.dropped_ = s.dropped;
  buckets.bbox_min_ = s.lo;
  buckets.bbox_max_ = s.hi;
  buckets.normals_ = s.normals;
  buckets.halo_ = halo;
  buckets.metadata_ = std::move(s.metadata);
  return buckets;
}

}  // namespace sspc::streaming
