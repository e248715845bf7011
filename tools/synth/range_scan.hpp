#pragma once
// A simulated range scan of a HeightScene, streamed block by block.
//
// Samples sit on a regular grid of the image plane, jittered slightly, so
// the density on the surface falls where it is steep. A sample is kept when
// the scene covers it and no hole hides it; its z is the scene's height plus
// Gaussian noise along the view direction, or, for a small share, an
// off-surface return. Every decision is a function of (seed, row, col).
//
// Exactly `points` points come out: the grid spacing is chosen from the
// count so the scene keeps its size, the grid is made just fine enough to
// have at least that many kept samples (counted in a first pass, which
// stores nothing), and the few surplus samples are dropped evenly along the
// scan order. Memory does not depend on the point count.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/point_block.hpp"
#include "tools/synth/height_scene.hpp"
#include "tools/synth/sample_random.hpp"
#include "tools/synth/scan_holes.hpp"

namespace sspc::tools {

inline constexpr std::uint64_t kMaxScanPoints = 10'000'000'000ull;

struct RangeScanOptions {
  std::uint64_t points = 0;  // in [1, kMaxScanPoints]
  std::uint64_t seed = 1;
  double noise = -1;              // sigma along z in scene units; negative: 0.2 x spacing
  double outlier_share = 0.0005;  // in [0, 0.5]
  int holes = 4;                  // in [0, 64]
};

// Regular image-plane grid centred on the scene's extent.
struct ScanGrid {
  double spacing = 0;
  std::uint64_t rows = 0, cols = 0;
  double x0 = 0, y0 = 0;  // position of node (0, 0)

  static ScanGrid covering(const PlaneRect& extent, double spacing);
};

class RangeScan {
 public:
  // Keeps a reference to `scene`, which must outlive the scan. Throws
  // sspc::Error(InvalidArgument) for options out of range.
  RangeScan(const HeightScene& scene, const RangeScanOptions& options);

  // Replaces the contents of `block` with the next up to `max_points`
  // points (no normals); returns how many, 0 once all were produced.
  std::size_t next(io::PointBlock& block, std::size_t max_points);

  std::uint64_t points() const { return points_; }
  std::uint64_t emitted() const { return emitted_; }
  double spacing() const { return grid_.spacing; }
  double noise() const { return noise_; }
  const ScanGrid& grid() const { return grid_; }
  // Kept samples of the grid before the surplus is dropped (>= points()).
  std::uint64_t candidates() const { return candidates_; }
  const std::vector<ScanHole>& holes() const { return holes_; }

 private:
  struct Site {
    double x, y;
    SplitMix64 rng;  // continues the sample's own stream after the jitter
  };

  Site site(const ScanGrid& grid, std::uint64_t row, std::uint64_t col) const;
  bool kept(const Site& site) const;
  bool hidden(double x, double y) const;
  double covered_share() const;
  std::uint64_t count_kept(const ScanGrid& grid) const;
  void choose_grid();
  double sample_z(Site& site) const;
  void advance();

  const HeightScene& scene_;
  PlaneRect extent_;
  HeightRange outlier_band_;
  std::uint64_t points_;
  std::uint64_t key_;
  double outlier_share_;
  std::vector<ScanHole> holes_;
  ScanGrid grid_;
  std::uint64_t candidates_ = 0;
  double noise_ = 0;
  // Walk state: the next grid node, and the even-thinning accumulator.
  std::uint64_t row_ = 0, col_ = 0;
  std::uint64_t thinning_ = 0;
  std::uint64_t emitted_ = 0;
};

}  // namespace sspc::tools
