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

double RadialGrid::interpolate(std::span<const float> heights, double u,
                               double v) const {
  double phi = std::atan2(v, u);
  if (phi < 0) phi += 2 * std::numbers::pi;
  return interpolate_polar(heights, std::sqrt(u * u + v * v), phi);
}

}  // namespace sspc::engine
