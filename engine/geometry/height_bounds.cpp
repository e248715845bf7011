#include "engine/geometry/height_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace sspc::engine {

namespace {

// A Catmull-Rom sum of values within [lo, hi] stays within [lo - n (hi -
// lo), hi + n (hi - lo)]: its middle weights are positive, its end weights
// negative, they sum to 1, and the ends' share n = t (1 - t) / 2 is at
// most 1/8. Rings and angles are both interpolated so.
constexpr double kCubicOvershoot = 0.125;

HeightBounds::Range overshot(double lo, double hi) {
  const double spread = hi - lo;
  return {lo - kCubicOvershoot * spread, hi + kCubicOvershoot * spread};
}

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

void HeightBounds::bands(std::span<const float> heights, std::span<Range> out) const {
  const int b = grid_.bins();
  // Each ring's interpolation along its angle, at any angle.
  std::vector<Range> rings(static_cast<std::size_t>(b));
  for (int i = 0; i < b; ++i) {
    const float* ring = heights.data() + static_cast<std::size_t>(i) * b;
    double lo = kInf, hi = -kInf;
    bool finite = true;
    for (int j = 0; j < b; ++j) {
      lo = std::min(lo, double{ring[j]});
      hi = std::max(hi, double{ring[j]});
      finite = finite && std::isfinite(ring[j]);
    }
    rings[i] = finite ? overshot(lo, hi) : Range{-kInf, kInf};
  }
  // The centre blends ring 0's mean (within ring 0's range) with ring 0's
  // value at the angle; beyond the outer ring that ring's value stands.
  out[0] = rings[0];
  out[b] = rings[b - 1];
  for (int i0 = 0; i0 + 1 < b; ++i0) {
    double lo = kInf, hi = -kInf;
    for (int k = 0; k < 4; ++k) {
      const Range& r = rings[std::clamp(i0 - 1 + k, 0, b - 1)];
      lo = std::min(lo, r.lo);
      hi = std::max(hi, r.hi);
    }
    out[i0 + 1] = std::isfinite(hi - lo) ? overshot(lo, hi) : Range{-kInf, kInf};
  }
}

HeightBounds::Range HeightBounds::near(std::span<const float> heights, int band, double u, double v) const {
  const int b = grid_.bins();
  // The stencil's first column j0 is its angle's bin, floor(y) with y in
  // [0, b] (b itself taken as b - 1), and it reads columns j0 - 1 .. j0 + 2.
  // y is known to within dy here: every bin it may fall in is read.
  const double to_bins = b / (2 * std::numbers::pi);
  const double y = rough_angle(u, v) * to_bins, dy = kAngleError * to_bins;
  const int j_lo = std::clamp(static_cast<int>(std::floor(y - dy)), 0, b - 1);
  const int j_hi = std::clamp(static_cast<int>(std::floor(y + dy)), 0, b - 1);
  // The columns, wrapped round the ring once for all rings; every column
  // where that would be more than a ring (dy is a small share of a bin on
  // any grid but a very fine one).
  constexpr int kMaxColumns = 8;
  int cols[kMaxColumns];
  const bool window = j_hi - j_lo + 4 <= std::min(kMaxColumns, b);
  const int count = window ? j_hi - j_lo + 4 : b;
  for (int k = 0, j = j_lo - 1; window && k < count; ++k, ++j) cols[k] = j < 0 ? j + b : (j >= b ? j - b : j);
  const auto ring_range = [&](int i) {
    const float* ring = heights.data() + static_cast<std::size_t>(i) * b;
    if (!window) {
      const auto [lo, hi] = std::minmax_element(ring, ring + b);
      return overshot(*lo, *hi);
    }
    float lo = ring[cols[0]], hi = lo;
    for (int k = 1; k < count; ++k) {
      lo = std::min(lo, ring[cols[k]]);
      hi = std::max(hi, ring[cols[k]]);
    }
    return overshot(lo, hi);
  };
  if (band == b) return ring_range(b - 1);  // beyond the outer ring: that ring's value
  const int i0 = band - 1;
  double lo = kInf, hi = -kInf;
  for (int i = std::max(i0 - 1, 0); i <= std::min(i0 + 2, b - 1); ++i) {
    const Range r = ring_range(i);
    lo = std::min(lo, r.lo);
    hi = std::max(hi, r.hi);
  }
  return overshot(lo, hi);
}

double HeightBounds::rough_angle(double u, double v) {
  // atan on [0, 1] as an odd quintic (a least-squares fit weighted to its
  // largest error, 6.4e-4 rad), then the octant's symmetries.
  constexpr double c1 = 0.9953806570803225, c3 = -0.28881445190335675, c5 = 0.0794625707058603;
  const double a = std::abs(u), c = std::abs(v);
  const double big = std::max(a, c), small = std::min(a, c);
  if (!(big > 0)) return 0;
  const double t = small / big, t2 = t * t;
  double phi = t * (c1 + t2 * (c3 + t2 * c5));
  if (c > a) phi = std::numbers::pi / 2 - phi;
  if (u < 0) phi = std::numbers::pi - phi;
  if (v < 0) phi = 2 * std::numbers::pi - phi;
  return phi;
}

}  // namespace sspc::engine
