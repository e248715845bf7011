#pragma once
// Where a patch holds surface: the radial extent of the input points in each
// of kSectors angular sectors, quantized upward to kLevels steps of R/kLevels.
// A few bits per seed clip borders and large holes; per-bin occupancy masks
// would cost far more and mostly encode sampling noise.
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
    double phi = std::atan2(v, u);
    if (phi < 0) phi += 2 * std::numbers::pi;
    const int s = static_cast<int>(phi * kSectors / (2 * std::numbers::pi));
    return s >= kSectors ? kSectors - 1 : s;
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
  double extent_at_angle(double phi) const {
    const double x = phi * kSectors / (2 * std::numbers::pi) - 0.5;
    const double fl = std::floor(x);
    const double f = x - fl;
    const int s0 = (static_cast<int>(fl) + kSectors) % kSectors;
    const int s1 = (s0 + 1) % kSectors;
    return ((1 - f) * extent[s0] + f * extent[s1]) / kLevels;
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
