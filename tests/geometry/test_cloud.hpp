#pragma once
// Deterministic test clouds for the geometry and codec tests: a splitmix64
// stream with hand-written uniform and normal mappings, so every standard
// library produces the same points.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sspc::test {

class CloudRng {
 public:
  explicit CloudRng(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1) from the top 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform in [0, n); the modulo bias is irrelevant at test sizes.
  std::uint64_t below(std::uint64_t n) { return next() % n; }
  bool coin(double p_true) { return uniform() < p_true; }
  // Standard normal by Box-Muller; 1 - u keeps the logarithm finite.
  double normal() {
    const double u = 1.0 - uniform();
    const double v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
  }
  // Uniform on the unit sphere.
  Eigen::Vector3d direction() {
    const double z = uniform(-1, 1);
    const double phi = uniform(0, 2 * std::numbers::pi);
    const double s = std::sqrt(std::max(0.0, 1 - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
  }
  // Uniform in the disc of radius r, as (u, v).
  Eigen::Vector2d in_disc(double r) {
    while (true) {
      const Eigen::Vector2d p(uniform(-r, r), uniform(-r, r));
      if (p.squaredNorm() <= r * r) return p;
    }
  }

 private:
  std::uint64_t state_;
};

inline void push_point(std::vector<double>& xyz, const Eigen::Vector3d& p) {
  xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
}

inline Eigen::Vector3d point_at(const std::vector<double>& xyz, std::size_t i) {
  return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
}

// An orthonormal right-handed basis (t1, t2, n) around the unit vector n.
struct Basis {
  Eigen::Vector3d t1, t2, n;
};

inline Basis basis_around(const Eigen::Vector3d& normal) {
  Basis b;
  b.n = normal.normalized();
  const Eigen::Vector3d away =
      std::abs(b.n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  b.t1 = away.cross(b.n).normalized();
  b.t2 = b.n.cross(b.t1);
  return b;
}

// n uniform points in [0, side)^3.
inline std::vector<double> uniform_box(std::size_t n, double side, CloudRng& rng) {
  std::vector<double> xyz;
  xyz.reserve(3 * n);
  for (std::size_t i = 0; i < 3 * n; ++i) xyz.push_back(rng.uniform(0, side));
  return xyz;
}

// nx * ny grid on the plane z = 0, row-major, corner at the origin.
inline std::vector<double> grid_plane(std::size_t nx, std::size_t ny, double step) {
  std::vector<double> xyz;
  xyz.reserve(3 * nx * ny);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      push_point(xyz, {static_cast<double>(i) * step, static_cast<double>(j) * step, 0.0});
  return xyz;
}

// n points uniform in the disc of `radius` about `centre` in the plane of
// `normal`, displaced along the normal by Gaussian noise `sigma`.
inline std::vector<double> noisy_disc(std::size_t n, const Eigen::Vector3d& centre,
                                      const Eigen::Vector3d& normal, double radius,
                                      double sigma, CloudRng& rng) {
  const Basis b = basis_around(normal);
  std::vector<double> xyz;
  xyz.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d uv = rng.in_disc(radius);
    push_point(xyz, centre + uv.x() * b.t1 + uv.y() * b.t2 + sigma * rng.normal() * b.n);
  }
  return xyz;
}

// Points of a height field h(u, v) in local coordinates, on a jittered
// lattice of `step` over the disc of radius r, kept when within the ball of
// radius r (what a radius search around the patch centre returns).
template <class Height>
std::vector<Eigen::Vector3d> local_height_field(double r, double step, Height&& h,
                                                double sigma, CloudRng& rng) {
  std::vector<Eigen::Vector3d> local;
  const int m = static_cast<int>(std::ceil(r / step));
  for (int j = -m; j <= m; ++j)
    for (int i = -m; i <= m; ++i) {
      const double u = (i + rng.uniform(-0.4, 0.4)) * step;
      const double v = (j + rng.uniform(-0.4, 0.4)) * step;
      const Eigen::Vector3d p(u, v, h(u, v) + sigma * rng.normal());
      if (p.norm() <= r) local.push_back(p);
    }
  return local;
}

// One frame of a spinning sensor at the origin: `lasers` rings from -15 to
// +1 degrees of elevation, `columns` shots per turn with a little azimuth
// jitter and range noise `sigma`, over a ground plane 1.7 below the sensor
// and inside a round wall of radius 20 (x, y, z triples).
inline std::vector<double> ring_scan(int lasers, int columns, double sigma, std::uint64_t seed) {
  CloudRng rng(seed);
  std::vector<double> xyz;
  constexpr double kDegree = std::numbers::pi / 180;
  for (int l = 0; l < lasers; ++l) {
    const double elevation = (-15.0 + 16.0 * l / lasers) * kDegree;
    for (int c = 0; c < columns; ++c) {
      const double azimuth = (c + rng.uniform(-0.02, 0.02)) * 2 * std::numbers::pi / columns;
      const double to_wall = 20 / std::cos(elevation);
      const double to_ground = elevation < 0 ? -1.7 / std::sin(elevation) : to_wall;
      const double range = std::min(to_wall, to_ground) + sigma * rng.normal();
      xyz.insert(xyz.end(), {range * std::cos(elevation) * std::cos(azimuth),
                             range * std::cos(elevation) * std::sin(azimuth), range * std::sin(elevation)});
    }
  }
  return xyz;
}

}  // namespace sspc::test
