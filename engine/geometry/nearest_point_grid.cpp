#include "engine/geometry/nearest_point_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "error/error.hpp"

namespace sspc::engine {
namespace {

// Points per column on a flat cloud: few enough that the nine columns are
// a short scan, enough that the nearest point is mostly among them.
constexpr double kPointsPerColumn = 2;
// Rings of columns around the query's whose gaps are worked out ahead, the
// rest's when read: on autzen all but 67 of 220,000 queries settle within
// the first ring, and working out three rings ahead took about 1 ms of the
// transfer's 15 ms of queries.
constexpr std::size_t kMaxRing = 1;
// Rings read before the caller is left to its tree: up to 33 x 33 columns.
// An outlier of an aerial scan mostly settles within them; the tree, whose
// build the grid saves wherever no point ties, is quicker for one farther.
constexpr std::size_t kFarthestRing = 16;
// Columns of up to this many points are read whole.
constexpr std::uint32_t kWholeColumn = 8;

double squared(double v) { return v * v; }

}  // namespace

NearestPointGrid::NearestPointGrid(std::span<const double> xyz) {
  const std::size_t n = xyz.size() / 3;
  if (xyz.size() % 3 != 0 || n >= std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::InvalidArgument, "nearest-point grid: " + std::to_string(xyz.size()) + " coordinates");
  original_.resize(n);
  if (n == 0) return;
  double hi[2];
  for (int a = 0; a < 2; ++a) lo_[a] = hi[a] = xyz[a];
  double magnitude = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double v = xyz[3 * i + a];
      if (!std::isfinite(v)) throw Error(ErrorCode::InvalidArgument, "nearest-point grid: a coordinate is not finite");
      magnitude = std::max(magnitude, std::fabs(v));
      if (a < 2) lo_[a] = std::min(lo_[a], v), hi[a] = std::max(hi[a], v);
    }
  }
  const double wx = hi[0] - lo_[0], wy = hi[1] - lo_[1];
  const double area = std::max(wx, 1e-300) * std::max(wy, 1e-300);
  cell_ = std::sqrt(area * kPointsPerColumn / static_cast<double>(n));
  // A line of points (or one spot) along z: one column per extent.
  cell_ = std::max({cell_, std::max(wx, wy) / static_cast<double>(n), std::numeric_limits<double>::min()});
  nx_ = static_cast<std::size_t>(std::min(wx / cell_, 4.0 * n)) + 1;
  ny_ = static_cast<std::size_t>(std::min(wy / cell_, 4.0 * n)) + 1;
  if (nx_ * ny_ > 4 * n + 4) nx_ = ny_ = 1;  // degenerate extents: one column, still exact
  // Rounding in a cell's bounds and in the gaps is far below this.
  slack_ = 1e-9 * (magnitude + cell_);
  const auto column_of = [&](std::size_t i) {
    std::size_t c[2];
    const std::size_t count[2] = {nx_, ny_};
    for (int a = 0; a < 2; ++a) {
      const double f = std::floor((xyz[3 * i + a] - lo_[a]) / cell_);
      c[a] = f <= 0 ? 0 : std::min(static_cast<std::size_t>(f), count[a] - 1);
    }
    return c[1] * nx_ + c[0];
  };
  std::vector<std::uint32_t> column(n);
  column_start_.assign(nx_ * ny_ + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++column_start_[(column[i] = static_cast<std::uint32_t>(column_of(i))) + 1];
  std::partial_sum(column_start_.begin(), column_start_.end(), column_start_.begin());
  std::vector<std::uint32_t> fill(column_start_.begin(), column_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) original_[fill[column[i]]++] = static_cast<std::uint32_t>(i);
  for (std::size_t c = 0; c + 1 < column_start_.size(); ++c)
    std::sort(original_.begin() + column_start_[c], original_.begin() + column_start_[c + 1],
              [&](std::uint32_t a, std::uint32_t b) { return xyz[3 * std::size_t{a} + 2] < xyz[3 * std::size_t{b} + 2]; });
  x_.resize(n), y_.resize(n), z_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = original_[k];
    x_[k] = xyz[3 * i], y_[k] = xyz[3 * i + 1], z_[k] = xyz[3 * i + 2];
  }
}

void NearestPointGrid::scan_column(std::size_t column, const double* query, Best& best) const {
  const std::uint32_t begin = column_start_[column], end = column_start_[column + 1];
  if (begin == end) return;
  const double qz = query[2];
  const auto visit = [&](std::uint32_t k) {
    // The k-d tree's sum, in its order and form (nanoflann's L2_Simple_Adaptor).
    const double dx = query[0] - x_[k], dy = query[1] - y_[k], dz = query[2] - z_[k];
    double d = 0;
    d += dx * dx;
    d += dy * dy;
    d += dz * dz;
    if (d < best.distance) {
      best = {d, k, 1};
    } else if (d == best.distance) {
      ++best.holders;
    }
  };
  // A short column is read whole: its search would cost more.
  if (end - begin <= kWholeColumn) {
    for (std::uint32_t k = begin; k < end; ++k) visit(k);
    return;
  }
  // The first point at or above the query's height; then outward both ways
  // while the height difference alone leaves room for a point as near as
  // the best (its distance is at least dz², rounding being monotone).
  const std::uint32_t up = static_cast<std::uint32_t>(std::lower_bound(z_.begin() + begin, z_.begin() + end, qz) - z_.begin());
  for (std::uint32_t k = up; k < end && squared(z_[k] - qz) <= best.distance; ++k) visit(k);
  for (std::uint32_t k = up; k > begin && squared(qz - z_[k - 1]) <= best.distance; --k) visit(k - 1);
}

double NearestPointGrid::axis_gap(int axis, std::size_t c, double q) const {
  const std::size_t count = axis == 0 ? nx_ : ny_;
  // The edge columns hold every point beyond the grid's extent.
  const double low = c == 0 ? -std::numeric_limits<double>::infinity() : lo_[axis] + static_cast<double>(c) * cell_;
  const double high = c + 1 == count ? std::numeric_limits<double>::infinity() : lo_[axis] + static_cast<double>(c + 1) * cell_;
  const double g = std::max({low - q, q - high, 0.0});
  return squared(std::max(g - slack_, 0.0));
}

std::optional<std::uint32_t> NearestPointGrid::sole_nearest(const double* query) const {
  if (original_.empty()) return std::nullopt;
  std::size_t q[2];
  const std::size_t count[2] = {nx_, ny_};
  for (int a = 0; a < 2; ++a) {
    const double f = std::floor((query[a] - lo_[a]) / cell_);
    q[a] = f <= 0 ? 0 : static_cast<std::size_t>(std::min(f, static_cast<double>(count[a] - 1)));
  }
  // The squared x and y gaps from the query to the columns within
  // kMaxRing of its own, each axis once.
  double gap_x[2 * kMaxRing + 1], gap_y[2 * kMaxRing + 1];
  const std::size_t gx0 = q[0] >= kMaxRing ? q[0] - kMaxRing : 0, gx1 = std::min(q[0] + kMaxRing, nx_ - 1);
  const std::size_t gy0 = q[1] >= kMaxRing ? q[1] - kMaxRing : 0, gy1 = std::min(q[1] + kMaxRing, ny_ - 1);
  for (std::size_t c = gx0; c <= gx1; ++c) gap_x[c - gx0] = axis_gap(0, c, query[0]);
  for (std::size_t c = gy0; c <= gy1; ++c) gap_y[c - gy0] = axis_gap(1, c, query[1]);
  Best best{std::numeric_limits<double>::infinity(), 0, 0};
  // The query's own column first: its points bound the others' scans.
  scan_column(q[1] * nx_ + q[0], query, best);
  const auto gap = [&](std::size_t cx, std::size_t cy) {
    if (cx < gx0 || cx > gx1 || cy < gy0 || cy > gy1) return axis_gap(0, cx, query[0]) + axis_gap(1, cy, query[1]);
    return gap_x[cx - gx0] + gap_y[cy - gy0];
  };
  // The ring that reaches the grid's farthest edge from the query's column:
  // no column lies beyond it. A grid of one column is read already.
  const std::size_t edge_ring = std::max({q[0], nx_ - 1 - q[0], q[1], ny_ - 1 - q[1]});
  bool settled = edge_ring == 0;
  for (std::size_t ring = 1; ring <= std::min(edge_ring, kFarthestRing) && !settled; ++ring) {
    // The columns at Chebyshev distance `ring` from the query's.
    const std::size_t x0 = q[0] >= ring ? q[0] - ring : 0, x1 = std::min(q[0] + ring, nx_ - 1);
    const std::size_t y0 = q[1] >= ring ? q[1] - ring : 0, y1 = std::min(q[1] + ring, ny_ - 1);
    for (std::size_t cy = y0; cy <= y1; ++cy) {
      const bool edge_row = cy + ring == q[1] || cy == q[1] + ring;
      for (std::size_t cx = x0; cx <= x1; ++cx) {
        if (!edge_row && cx + ring != q[0] && cx != q[0] + ring) continue;  // scanned in an inner ring
        if (gap(cx, cy) > best.distance) continue;
        scan_column(cy * nx_ + cx, query, best);
      }
    }
    // Every column not yet scanned lies beyond this ring: the nearest of
    // them is as far as the ring's outer border, less the slack (none
    // beyond the grid's edges: infinitely far).
    double margin = std::numeric_limits<double>::infinity();
    if (q[0] >= ring + 1) margin = std::min(margin, query[0] - (lo_[0] + static_cast<double>(q[0] - ring) * cell_));
    if (q[0] + ring + 1 < nx_) margin = std::min(margin, lo_[0] + static_cast<double>(q[0] + ring + 1) * cell_ - query[0]);
    if (q[1] >= ring + 1) margin = std::min(margin, query[1] - (lo_[1] + static_cast<double>(q[1] - ring) * cell_));
    if (q[1] + ring + 1 < ny_) margin = std::min(margin, lo_[1] + static_cast<double>(q[1] + ring + 1) * cell_ - query[1]);
    margin -= slack_;
    settled = best.holders > 0 && (margin == std::numeric_limits<double>::infinity() ||
                                   (margin > 0 && best.distance < margin * margin * (1 - 1e-9)));
  }
  if (!settled || best.holders != 1) return std::nullopt;
  return original_[best.slot];
}

}  // namespace sspc::engine
