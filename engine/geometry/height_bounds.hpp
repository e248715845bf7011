#pragma once
// Bounds of the heights RadialGrid::interpolate_polar can give, without its
// angle. Whether a point lies within a tolerance of a patch's surface needs
// only to know where the interpolated height lies, and most points lie far
// inside the tolerance: bounds decide them without the polar angle's atan2
// and the stencil's weights. The bounds hold in exact arithmetic; a caller
// keeps a margin for the interpolation's rounding.
#include <span>

#include "engine/geometry/radial_grid.hpp"

namespace sspc::engine {

class HeightBounds {
 public:
  struct Range {
    double lo = 0, hi = 0;
  };

  // grid must outlive the bounds.
  explicit HeightBounds(const RadialGrid& grid) : grid_(grid) {}

  // Over every angle, per band of rho (RadialGrid::band_of): out holds
  // grid.band_count() ranges. A band whose rings hold a height that is not
  // finite bounds nothing (-inf, inf).
  void bands(std::span<const float> heights, std::span<Range> out) const;
  // Over the angles near that of (u, v) only (the columns its stencil may
  // read, given the angle to within kAngleError), in band 1 .. bins() of
  // the point's rho. The heights of the band's rings must be finite.
  Range near(std::span<const float> heights, int band, double u, double v) const;

  // The polar angle of (u, v) in [0, 2 pi], within kAngleError of the one
  // the surface sampler takes (atan2, moved into [0, 2 pi)).
  static double rough_angle(double u, double v);
  static constexpr double kAngleError = 2e-3;  // radians; the fit's error is 6.4e-4

 private:
  const RadialGrid& grid_;
};

}  // namespace sspc::engine
