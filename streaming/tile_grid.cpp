#include "streaming/tile_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "error/error.hpp"

namespace sspc::streaming {

namespace {

// Cells needed to cover `extent` with side `size`. A ratio that is an
// integer up to rounding must not gain a nearly empty extra cell; the loop
// then makes sure the far edge really reaches the extent.
std::size_t cells_for(double lo, double hi, double size) {
  if (hi <= lo) return 1;
  const double ratio = (hi - lo) / size;
  // A side far too small for this axis: report a count that loses the
  // comparison instead of converting an enormous double.
  constexpr double kHopeless = 4.0 * static_cast<double>(TileGrid::kMaxTiles);
  if (ratio > kHopeless) return static_cast<std::size_t>(kHopeless);
  auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(ratio * (1 - 1e-12))));
  while (lo + static_cast<double>(n) * size < hi) ++n;
  return n;
}

struct Choice {
  double size = 1;
  std::size_t columns = 1;
  std::size_t rows = 1;
  double score = std::numeric_limits<double>::infinity();
};

// Keeps the candidate side whose tile count is nearest `wanted` in ratio;
// ties go to the coarser grid (fewer, fuller tiles).
void consider(Choice& best, double size, const std::array<double, 3>& lo,
              const std::array<double, 3>& hi, double wanted) {
  const std::size_t c = cells_for(lo[0], hi[0], size);
  const std::size_t r = cells_for(lo[1], hi[1], size);
  const double count = static_cast<double>(c) * static_cast<double>(r);
  const double score = std::abs(std::log(count / wanted));
  const double best_count = static_cast<double>(best.columns * best.rows);
  if (score < best.score || (score == best.score && count < best_count))
    best = {size, c, r, score};
}

}  // namespace

TileGrid::TileGrid(std::array<double, 3> origin, double tile_size,
                   std::size_t columns, std::size_t rows, double z_max)
    : origin_(origin), size_(tile_size), columns_(columns), rows_(rows), z_max_(z_max) {
  if (!std::isfinite(tile_size) || tile_size <= 0 || columns == 0 || rows == 0)
    throw Error(ErrorCode::InvalidArgument, "tile grid: tile size must be positive and the grid non-empty");
  if (columns > kMaxTiles / rows)
    throw Error(ErrorCode::InvalidArgument, "tile grid: " + std::to_string(columns) + " x " +
                                                std::to_string(rows) + " tiles is over the limit of " +
                                                std::to_string(kMaxTiles));
}

TileGrid TileGrid::covering(const std::array<double, 3>& bbox_min,
                            const std::array<double, 3>& bbox_max,
                            std::uint64_t points, std::uint64_t target_points) {
  if (target_points == 0)
    throw Error(ErrorCode::InvalidArgument, "tile grid: target points per tile must be at least 1");
  const std::uint64_t wanted = std::max<std::uint64_t>(1, (points + target_points - 1) / target_points);
  if (wanted > kMaxTiles)
    throw Error(ErrorCode::LimitExceeded, "tile grid: " + std::to_string(points) + " points at " +
                                              std::to_string(target_points) + " per tile need " +
                                              std::to_string(wanted) + " tiles, over the limit of " +
                                              std::to_string(kMaxTiles));
  const double ex = bbox_max[0] - bbox_min[0];
  const double ey = bbox_max[1] - bbox_min[1];
  Choice best;
  if (ex > 0 || ey > 0) {
    // Square tiles fit an axis exactly only when the side divides it, so the
    // candidates are the extents divided by 1..wanted cells.
    for (std::uint64_t k = 1; k <= wanted; ++k) {
      const double kd = static_cast<double>(k);
      if (ex > 0) consider(best, ex / kd, bbox_min, bbox_max, static_cast<double>(wanted));
      if (ey > 0) consider(best, ey / kd, bbox_min, bbox_max, static_cast<double>(wanted));
    }
  }
  return TileGrid(bbox_min, best.size, best.columns, best.rows, bbox_max[2]);
}

std::size_t TileGrid::cell(int axis, double v) const {
  const std::size_t n = axis == 0 ? columns_ : rows_;
  const double t = std::floor((v - origin_[axis]) / size_);
  std::size_t k = 0;
  if (t > 0) k = t >= static_cast<double>(n) ? n - 1 : static_cast<std::size_t>(t);
  // The division may round across an edge; settle on the cell whose edges,
  // computed exactly as box() computes them, bracket v.
  while (k > 0 && v < edge(axis, k)) --k;
  while (k + 1 < n && v >= edge(axis, k + 1)) ++k;
  return k;
}

std::size_t TileGrid::tile_of(double x, double y) const {
  return index(cell(0, x), cell(1, y));
}

TileBox TileGrid::box(std::size_t tile) const {
  const std::size_t c = tile % columns_;
  const std::size_t r = tile / columns_;
  TileBox b;
  b.min = {edge(0, c), edge(1, r), origin_[2]};
  b.max = {edge(0, c + 1), edge(1, r + 1), z_max_};
  return b;
}

bool TileGrid::grown_contains(int axis, std::size_t k, double v, double halo) const {
  return v >= edge(axis, k) - halo && v <= edge(axis, k + 1) + halo;
}

void TileGrid::halo_tiles(double x, double y, double halo, std::vector<std::size_t>& out) const {
  out.clear();
  const std::size_t own = tile_of(x, y);
  // Candidate ranges are widened by one cell to absorb rounding of x +- halo;
  // the exact test below decides.
  const std::size_t c_lo = cell(0, x - halo), c_hi = cell(0, x + halo);
  const std::size_t r_lo = cell(1, y - halo), r_hi = cell(1, y + halo);
  const std::size_t c_first = c_lo > 0 ? c_lo - 1 : 0, c_last = std::min(c_hi + 1, columns_ - 1);
  const std::size_t r_first = r_lo > 0 ? r_lo - 1 : 0, r_last = std::min(r_hi + 1, rows_ - 1);
  for (std::size_t r = r_first; r <= r_last; ++r) {
    if (!grown_contains(1, r, y, halo)) continue;
    for (std::size_t c = c_first; c <= c_last; ++c) {
      const std::size_t t = index(c, r);
      if (t != own && grown_contains(0, c, x, halo)) out.push_back(t);
    }
  }
}

}  // namespace sspc::streaming
