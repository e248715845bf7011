#pragma once
// The radial sampling pattern of a patch (paper §4.2):
//   r_i = (1/2 + i) R / B,  theta_j = j 2 pi / B,  i, j = 0 .. B-1,
// sample s = i * B + j. The grid samples the disc unevenly (dense centre), so
// each sample carries a weight sqrt(area share): sparse coding in the weighted
// domain then minimises area-integrated squared height error.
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

}  // namespace sspc::engine
