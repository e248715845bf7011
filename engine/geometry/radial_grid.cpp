#include "engine/geometry/radial_grid.hpp"

#include <cmath>
#include <numbers>

namespace sspc::engine {

RadialGrid::RadialGrid(int bins, double radius) : bins_(bins), radius_(radius) {
  weights_.resize(static_cast<std::size_t>(bins) * bins);
  for (int i = 0; i < bins; ++i) {
    // Area of ring i is proportional to r_i; mean over rings of (1+2i)/B is 1.
    const double w = std::sqrt((1.0 + 2.0 * i) / bins);
    for (int j = 0; j < bins; ++j) weights_[i * bins + j] = w;
  }
}

double RadialGrid::angle(int j) const {
  return j * 2 * std::numbers::pi / bins_;
}

double RadialGrid::interpolate(std::span<const float> heights, double u,
                               double v) const {
  const int b = bins_;
  const double rho = std::sqrt(u * u + v * v);
  double phi = std::atan2(v, u);
  if (phi < 0) phi += 2 * std::numbers::pi;
  double y = phi * b / (2 * std::numbers::pi);
  int j0 = static_cast<int>(y);
  if (j0 >= b) j0 = b - 1;
  const double fy = y - j0;
  const int j1 = (j0 + 1) % b;
  auto ring_value = [&](int i) {
    const float* ring = heights.data() + static_cast<std::size_t>(i) * b;
    return (1 - fy) * ring[j0] + fy * ring[j1];
  };
  const double x = rho * b / radius_ - 0.5;
  if (x <= 0) {
    double centre = 0;
    for (int j = 0; j < b; ++j) centre += heights[j];
    centre /= b;
    const double t = rho / ring_radius(0);
    return centre + (ring_value(0) - centre) * t;
  }
  if (x >= b - 1) return ring_value(b - 1);
  const int i0 = static_cast<int>(x);
  const double fx = x - i0;
  return (1 - fx) * ring_value(i0) + fx * ring_value(i0 + 1);
}

}  // namespace sspc::engine
