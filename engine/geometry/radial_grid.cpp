#include "engine/geometry/radial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sspc::engine {

RadialGrid::RadialGrid(int bins, double radius) : bins_(bins), radius_(radius), rings_per_radius_(bins / radius) {
  weights_.resize(static_cast<std::size_t>(bins) * bins);
  for (int i = 0; i < bins; ++i) {
    // Area of ring i is proportional to r_i; mean over rings of (1+2i)/B is 1.
    const double w = std::sqrt((1.0 + 2.0 * i) / bins);
    for (int j = 0; j < bins; ++j) weights_[i * bins + j] = w;
  }
  positions_.resize(2 * weights_.size());
  for (int i = 0; i < bins; ++i)
    for (int j = 0; j < bins; ++j) {
      positions_[2 * (i * bins + j)] = ring_radius(i) * std::cos(angle(j));
      positions_[2 * (i * bins + j) + 1] = ring_radius(i) * std::sin(angle(j));
    }
}

double RadialGrid::angle(int j) const {
  return j * 2 * std::numbers::pi / bins_;
}

namespace {

// Catmull-Rom weights for the four samples around fraction t of the middle
// interval: the outer rings' arcs are long (0.4 R), and linear interpolation
// along them would cut through curved patches.
void cubic_weights(double t, double w[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2 * t2 - t);
  w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
  w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
}

}  // namespace

double RadialGrid::interpolate(std::span<const float> heights, double u,
                               double v) const {
  double phi = std::atan2(v, u);
  if (phi < 0) phi += 2 * std::numbers::pi;
  return interpolate_polar(heights, std::sqrt(u * u + v * v), phi);
}

double RadialGrid::interpolate_polar(std::span<const float> heights, double rho,
                                     double phi) const {
  return apply(heights, stencil(rho, phi));
}

RadialGrid::Stencil RadialGrid::stencil(double rho, double phi) const {
  const int b = bins_;
  Stencil s;
  const double y = phi * b / (2 * std::numbers::pi);
  int j0 = static_cast<int>(y);
  if (j0 >= b) j0 = b - 1;
  cubic_weights(y - j0, s.wa);
  // Columns j0 - 1 .. j0 + 2 wrapped around the ring, without a division
  // each (this runs for every point a patch projects).
  for (int k = 0; k < 4; ++k) {
    int j = j0 - 1 + k;
    while (j < 0) j += b;
    while (j >= b) j -= b;
    s.cols[k] = j;
  }
  const double x = rho * b / radius_ - 0.5;
  if (x <= 0) {
    s.kind = Stencil::Kind::Centre;
    s.t = rho / ring_radius(0);
    return s;
  }
  if (x >= b - 1) {
    s.kind = Stencil::Kind::Outer;
    return s;
  }
  const int i0 = static_cast<int>(x);
  cubic_weights(x - i0, s.wr);
  // Beyond the first and last rings the end rings repeat.
  for (int k = 0; k < 4; ++k) s.rings[k] = std::clamp(i0 - 1 + k, 0, b - 1);
  return s;
}

double RadialGrid::apply(std::span<const float> heights, const Stencil& s) const {
  const int b = bins_;
  auto ring_value = [&](int i) {
    const float* ring = heights.data() + static_cast<std::size_t>(i) * b;
    return s.wa[0] * ring[s.cols[0]] + s.wa[1] * ring[s.cols[1]] + s.wa[2] * ring[s.cols[2]] +
           s.wa[3] * ring[s.cols[3]];
  };
  switch (s.kind) {
    case Stencil::Kind::Centre: {
      double centre = 0;
      for (int j = 0; j < b; ++j) centre += heights[j];
      centre /= b;
      return centre + (ring_value(0) - centre) * s.t;
    }
    case Stencil::Kind::Outer:
      return ring_value(b - 1);
    case Stencil::Kind::Rings:
      break;
  }
  double sum = 0;
  for (int k = 0; k < 4; ++k) sum += s.wr[k] * ring_value(s.rings[k]);
  return sum;
}

}  // namespace sspc::engine
