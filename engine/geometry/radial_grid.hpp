#pragma once
// The radial sampling pattern of a patch (paper §4.2):
//   r_i = (1/2 + i) R / B,  theta_j = j 2 pi / B,  i, j = 0 .. B-1,
// sample s = i * B + j. The grid samples the disc unevenly (dense centre), so
// each sample carries a weight sqrt(area share): sparse coding in the weighted
// domain then minimises area-integrated squared height error.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

namespace sspc::engine {

class RadialGrid {
 public:
  RadialGrid(int bins, double radius);

  int bins() const { return bins_; }
  int samples() const { return bins_ * bins_; }
  double radius() const { return radius_; }
  double ring_radius(int i) const { return (0.5 + i) * radius_ / bins_; }
  double angle(int j) const;
  // sqrt of the sample's share of the disc area, normalised to mean square 1.
  double weight(int sample) const { return weights_[sample]; }
  std::span<const double> weights() const { return weights_; }
  // Tangent-plane position of a sample.
  double sample_u(int sample) const { return positions_[2 * sample]; }
  double sample_v(int sample) const { return positions_[2 * sample + 1]; }

  // Height at tangent coordinates (u, v) from the B*B samples: bilinear in
  // (ring, angle), periodic in angle, blended to the mean of ring 0 at the
  // centre, constant beyond the outer ring.
  double interpolate(std::span<const float> heights, double u, double v) const;
  // The same at polar coordinates (rho >= 0, phi in [0, 2 pi)), for callers
  // that already hold them.
  double interpolate_polar(std::span<const float> heights, double rho, double phi) const;

  // Where polar coordinates fall among the samples and with what weights:
  // interpolate_polar in two halves, for a lattice of positions that many
  // patches sample with their own heights. apply(stencil(rho, phi)) is
  // interpolate_polar(rho, phi), to the bit.
  struct Stencil {
    enum class Kind : unsigned char { Centre, Rings, Outer } kind = Kind::Rings;
    int cols[4] = {0, 0, 0, 0};  // angle samples
    double wa[4] = {0, 0, 0, 0};
    int rings[4] = {0, 0, 0, 0};
    double wr[4] = {0, 0, 0, 0};
    double t = 0;  // Centre: the share of ring 0 against the centre's mean
  };
  Stencil stencil(double rho, double phi) const;
  double apply(std::span<const float> heights, const Stencil& s) const;

  // Which rings a stencil at rho reads, as stencil() tells it: band 0 the
  // centre disc, band i0 + 1 the interval from ring i0 to i0 + 1, band
  // bins() beyond the outer ring. -1 for a NaN, and where rho lies within
  // a hair (1e-9 of a ring step) of a band's edge: the band is found by a
  // multiplication where stencil() divides, which may round the other way
  // there.
  int band_count() const { return bins_ + 1; }
  int band_of(double rho) const {
    constexpr double kEdge = 1e-9;
    const double x = rho * rings_per_radius_ - 0.5;
    if (!(x < bins_ - 1 - kEdge)) return x > bins_ - 1 + kEdge ? bins_ : -1;  // NaN too
    if (x < kEdge) return x < -kEdge ? 0 : -1;
    const int i0 = static_cast<int>(x);
    const double f = x - i0;
    return f > kEdge && f < 1 - kEdge ? i0 + 1 : -1;
  }

 private:
  int bins_;
  double radius_;
  double rings_per_radius_;  // bins_ / radius_
  std::vector<double> weights_;
  std::vector<double> positions_;  // u, v per sample
};

// Inline: a patch's projection (the surface sampler's) runs them for every
// point it blends.
namespace radial_grid_detail {
// Catmull-Rom weights for the four samples around fraction t of the middle
// interval: the outer rings' arcs are long (0.4 R), and linear interpolation
// along them would cut through curved patches.
inline void cubic_weights(double t, double w[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2 * t2 - t);
  w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
  w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
}

}  // namespace radial_grid_detail

inline double RadialGrid::interpolate_polar(std::span<const float> heights, double rho, double phi) const {
  return apply(heights, stencil(rho, phi));
}

inline RadialGrid::Stencil RadialGrid::stencil(double rho, double phi) const {
  const int b = bins_;
  Stencil s;
  const double y = phi * b / (2 * std::numbers::pi);
  int j0 = static_cast<int>(y);
  if (j0 >= b) j0 = b - 1;
  radial_grid_detail::cubic_weights(y - j0, s.wa);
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
  radial_grid_detail::cubic_weights(x - i0, s.wr);
  // Beyond the first and last rings the end rings repeat.
  for (int k = 0; k < 4; ++k) s.rings[k] = std::clamp(i0 - 1 + k, 0, b - 1);
  return s;
}

inline double RadialGrid::apply(std::span<const float> heights, const Stencil& s) const {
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
