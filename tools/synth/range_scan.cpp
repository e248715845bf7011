#include "tools/synth/range_scan.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "error/error.hpp"

namespace sspc::tools {
namespace {

constexpr std::uint64_t kSampleSalt = 0x73616D706C65ull;  // "sample"
constexpr double kDefaultNoiseRatio = 0.2;                // sigma / spacing
constexpr double kJitter = 0.2;                           // of the spacing, each way, on each axis
// Surplus aimed for over the requested count, so that one counting pass
// nearly always suffices; the surplus is then thinned out evenly.
constexpr double kSurplus = 0.005;
constexpr int kShareLattice = 512;  // nodes per axis of the coverage estimate
constexpr int kMaxGridAttempts = 40;
constexpr int kMaxHoles = 64;
constexpr double kMaxOutlierShare = 0.5;
// Off-surface returns land this far from the surface, as a share of the
// outlier band: well clear of the noise, never outside the object's z range.
constexpr double kOutlierNearest = 0.05, kOutlierFarthest = 0.2;

void check_options(const HeightScene& scene, const RangeScanOptions& options) {
  const std::string where = "range scan of '" + scene.name() + "': ";
  if (options.points < 1 || options.points > kMaxScanPoints)
    throw Error(ErrorCode::InvalidArgument, where + "point count " +
                                                std::to_string(options.points) + " outside [1, " +
                                                std::to_string(kMaxScanPoints) + "]");
  const PlaneRect extent = scene.extent();
  if (!(extent.width() > 0.0 && extent.height() > 0.0))
    throw Error(ErrorCode::Internal, where + "scene extent is empty");
  const double diagonal = std::hypot(extent.width(), extent.height());
  if (!std::isfinite(options.noise) || options.noise > diagonal)
    throw Error(ErrorCode::InvalidArgument, where + "noise " + std::to_string(options.noise) +
                                                " is not finite or exceeds the scene's size " +
                                                std::to_string(diagonal));
  if (!(options.outlier_share >= 0.0 && options.outlier_share <= kMaxOutlierShare))
    throw Error(
        ErrorCode::InvalidArgument,
        where + "outlier share " + std::to_string(options.outlier_share) + " outside [0, 0.5]");
  if (options.holes < 0 || options.holes > kMaxHoles)
    throw Error(ErrorCode::InvalidArgument,
                where + "hole count " + std::to_string(options.holes) + " outside [0, 64]");
}

}  // namespace

ScanGrid ScanGrid::covering(const PlaneRect& extent, double spacing) {
  ScanGrid grid;
  grid.spacing = spacing;
  grid.cols =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(extent.width() / spacing)));
  grid.rows =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(extent.height() / spacing)));
  grid.x0 =
      0.5 * (extent.x_min + extent.x_max) - 0.5 * static_cast<double>(grid.cols - 1) * spacing;
  grid.y0 =
      0.5 * (extent.y_min + extent.y_max) - 0.5 * static_cast<double>(grid.rows - 1) * spacing;
  return grid;
}

RangeScan::RangeScan(const HeightScene& scene, const RangeScanOptions& options)
    : scene_(scene),
      extent_(scene.extent()),
      outlier_band_(scene.outlier_band()),
      points_(options.points),
      key_(stream_key(options.seed, kSampleSalt)),
      outlier_share_(options.outlier_share) {
  check_options(scene, options);
  holes_ = make_scan_holes(extent_, options.seed, options.holes);
  choose_grid();
  noise_ = options.noise < 0.0 ? kDefaultNoiseRatio * grid_.spacing : options.noise;
}

RangeScan::Site RangeScan::site(const ScanGrid& grid, std::uint64_t row, std::uint64_t col) const {
  Site s{0.0, 0.0, SplitMix64(sample_key(key_, row, col))};
  const double jx = kJitter * (2.0 * s.rng.uniform() - 1.0);
  const double jy = kJitter * (2.0 * s.rng.uniform() - 1.0);
  s.x = grid.x0 + (static_cast<double>(col) + jx) * grid.spacing;
  s.y = grid.y0 + (static_cast<double>(row) + jy) * grid.spacing;
  return s;
}

bool RangeScan::hidden(double x, double y) const {
  return std::any_of(holes_.begin(), holes_.end(),
                     [&](const ScanHole& hole) { return hole.contains(x, y); });
}

bool RangeScan::kept(const Site& s) const {
  return scene_.covers(s.x, s.y) && !hidden(s.x, s.y);
}

double RangeScan::covered_share() const {
  std::uint64_t inside = 0;
  for (int i = 0; i < kShareLattice; ++i) {
    const double y = extent_.y_min + (i + 0.5) * extent_.height() / kShareLattice;
    for (int j = 0; j < kShareLattice; ++j) {
      const double x = extent_.x_min + (j + 0.5) * extent_.width() / kShareLattice;
      inside += scene_.covers(x, y) && !hidden(x, y);
    }
  }
  return static_cast<double>(inside) / (double{kShareLattice} * kShareLattice);
}

std::uint64_t RangeScan::count_kept(const ScanGrid& grid) const {
  std::uint64_t count = 0;
  for (std::uint64_t row = 0; row < grid.rows; ++row)
    for (std::uint64_t col = 0; col < grid.cols; ++col) count += kept(site(grid, row, col));
  return count;
}

void RangeScan::choose_grid() {
  const double target = static_cast<double>(points_) * (1.0 + kSurplus);
  const double share = std::max(covered_share(), 1.0 / (double{kShareLattice} * kShareLattice));
  double spacing = std::sqrt(extent_.width() * extent_.height() * share / target);
  for (int attempt = 0; attempt < kMaxGridAttempts; ++attempt) {
    const ScanGrid grid = ScanGrid::covering(extent_, spacing);
    const std::uint64_t count = count_kept(grid);
    if (count >= points_) {
      grid_ = grid;
      candidates_ = count;
      return;
    }
    // Too coarse: refine by the shortfall, and always by a little.
    const double ratio = count == 0 ? 0.25 : static_cast<double>(count) / target;
    spacing *= std::min(0.999, std::sqrt(ratio));
  }
  throw Error(ErrorCode::Internal, "range scan of '" + scene_.name() + "': no grid yields " +
                                       std::to_string(points_) + " points");
}

double RangeScan::sample_z(Site& s) const {
  const double surface = scene_.height(s.x, s.y);
  if (s.rng.uniform() >= outlier_share_) return surface + noise_ * s.rng.normal();
  const double band = outlier_band_.hi - outlier_band_.lo;
  const double offset = band * s.rng.uniform(kOutlierNearest, kOutlierFarthest);
  const bool above = s.rng.uniform() < 0.5;
  double z = above ? surface + offset : surface - offset;
  if (z > outlier_band_.hi || z < outlier_band_.lo) z = above ? surface - offset : surface + offset;
  return std::clamp(z, outlier_band_.lo, outlier_band_.hi);
}

// Moves to the next grid node in row order; row_ == rows past the last.
void RangeScan::advance() {
  if (++col_ < grid_.cols) return;
  col_ = 0;
  ++row_;
}

std::size_t RangeScan::next(io::PointBlock& block, std::size_t max_points) {
  if (max_points == 0)
    throw Error(ErrorCode::InvalidArgument,
                "range scan of '" + scene_.name() + "': block of 0 points requested");
  block.clear();
  const std::uint64_t want = std::min<std::uint64_t>(max_points, points_ - emitted_);
  // A caller may ask for everything at once; grow as needed past one block.
  constexpr std::uint64_t kReserveLimit = 65536;
  block.xyz.reserve(3 * std::min(want, kReserveLimit));
  std::uint64_t produced = 0;
  while (produced < want) {
    if (row_ >= grid_.rows)
      throw Error(ErrorCode::Internal, "range scan of '" + scene_.name() +
                                           "': grid exhausted after " + std::to_string(emitted_) +
                                           " points");
    Site s = site(grid_, row_, col_);
    advance();
    if (!kept(s)) continue;
    // Even thinning: keeps exactly points_ of the candidates_ kept samples.
    thinning_ += points_;
    if (thinning_ < candidates_) continue;
    thinning_ -= candidates_;
    const double z = sample_z(s);
    block.xyz.insert(block.xyz.end(), {s.x, s.y, z});
    ++produced;
    ++emitted_;
  }
  return static_cast<std::size_t>(produced);
}

}  // namespace sspc::tools
