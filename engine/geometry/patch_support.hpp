#pragma once
// Where a patch holds surface: the radial extent of the input points in each
// of kSectors angular sectors, quantized upward to kLevels steps of R/kLevels.
// A few bits per seed clip borders and large holes; per-bin occupancy masks
// would cost far more and mostly encode sampling noise.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace sspc::engine {

struct PatchSupport {
  static constexpr int kSectors = 8;
  static constexpr int kLevels = 8;
  std::array<std::uint8_t, kSectors> extent{};  // 0 .. kLevels

  static int sector_of(double u, double v) {
    // Sectors are octants: away from the axes and diagonals (by a millionth
    // of a radian, against the angle's rounding error of about 1e-15 cells)
    // the signs and the larger of |u|, |v| tell the octant that the angle
    // below falls in, without its atan2. Points on or near a boundary (and
    // NaNs) take the angle.
    if (const int octant = clear_octant(u, v); octant >= 0) return octant;
    double phi = std::atan2(v, u);
    if (phi < 0) phi += 2 * std::numbers::pi;
    const int s = static_cast<int>(phi * kSectors / (2 * std::numbers::pi));
    return s >= kSectors ? kSectors - 1 : s;
  }

  // The octant of (u, v), numbered as the angle's sectors are, when the
  // point lies clear of every octant boundary; -1 otherwise.
  static int clear_octant(double u, double v) {
    static_assert(kSectors == 8, "sectors are octants");
    constexpr double kClearance = 1e-6;  // relative to the larger of |u|, |v|
    const double a = std::abs(u), b = std::abs(v);
    const double larger = std::max(a, b), margin = kClearance * larger;
    if (!(std::min(a, b) > margin && std::abs(a - b) > margin)) return -1;
    const bool steep = b > a;  // nearer the v axis than the u axis
    if (u > 0 && v > 0) return steep ? 1 : 0;
    if (u < 0 && v > 0) return steep ? 2 : 3;
    if (u < 0 && v < 0) return steep ? 5 : 4;
    return steep ? 6 : 7;
  }

  bool full() const {
    for (auto e : extent)
      if (e != kLevels) return false;
    return true;
  }

  // Extent at angle of (u, v), linear between sector centres, in units of R.
  double extent_at(double u, double v) const {
    double phi = std::atan2(v, u);
    if (phi < 0) phi += 2 * std::numbers::pi;
    return extent_at_angle(phi);
  }

  // The same for phi in [0, 2 pi).
  double extent_at_angle(double phi) const { return extent_between(centres_around(phi)); }

  // The two sector centres either side of an angle, and its share of the
  // way from the first to the second: extent_at_angle in two halves, for a
  // caller that asks the same angles of many supports.
  struct Between {
    int s0 = 0, s1 = 0;
    double f = 0;
  };
  static Between centres_around(double phi) {
    const double x = phi * kSectors / (2 * std::numbers::pi) - 0.5;
    const double fl = std::floor(x);
    Between b;
    b.f = x - fl;
    b.s0 = (static_cast<int>(fl) + kSectors) % kSectors;
    b.s1 = (b.s0 + 1) % kSectors;
    return b;
  }
  double extent_between(const Between& b) const {
    return ((1 - b.f) * extent[b.s0] + b.f * extent[b.s1]) / kLevels;
  }

  // rho, phi: polar coordinates of the point, phi in [0, 2 pi).
  bool contains_polar(double rho, double phi, double radius) const {
    if (rho > radius) return false;
    return full() || rho <= extent_at_angle(phi) * radius;
  }

  bool contains(double u, double v, double radius) const {
    const double rho_sq = u * u + v * v;
    if (rho_sq > radius * radius) return false;
    const double e = extent_at(u, v) * radius;
    return rho_sq <= e * e;
  }
};

}  // namespace sspc::engine
