#pragma once
// Deterministic synthetic clouds for the metrics tests: a splitmix64 stream
// mapped to uniform and normal deviates by hand, so the clouds are the same
// under every standard library.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sspc::test {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal by Box-Muller; 1 - u keeps the logarithm finite.
  double normal() {
    const double u = 1.0 - uniform();
    const double v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }

 private:
  std::uint64_t state_;
};

// nx * ny grid on the plane z = 0 with the given step, row-major.
inline std::vector<double> plane_grid(std::size_t nx, std::size_t ny, double step) {
  std::vector<double> xyz;
  xyz.reserve(3 * nx * ny);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      xyz.push_back(static_cast<double>(i) * step);
      xyz.push_back(static_cast<double>(j) * step);
      xyz.push_back(0.0);
    }
  return xyz;
}

inline std::vector<double> translated(std::vector<double> xyz, double tx, double ty, double tz) {
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    xyz[i] += tx;
    xyz[i + 1] += ty;
    xyz[i + 2] += tz;
  }
  return xyz;
}

// Random points on the height field z = amplitude * sin(x) cos(y) over
// [0, side]^2, with Gaussian noise of deviation `noise` along z: a curved
// surface whose PCA normals are well conditioned.
inline std::vector<double> wavy_surface(std::size_t n, double side, double amplitude, double noise,
                                        SplitMix64& rng) {
  std::vector<double> xyz;
  xyz.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = rng.uniform(0, side);
    const double y = rng.uniform(0, side);
    xyz.push_back(x);
    xyz.push_back(y);
    xyz.push_back(amplitude * std::sin(x) * std::cos(y) + noise * rng.normal());
  }
  return xyz;
}

// Adds independent Gaussian noise of deviation `sigma` to every coordinate.
inline std::vector<double> jittered(std::vector<double> xyz, double sigma, SplitMix64& rng) {
  for (double& v : xyz) v += sigma * rng.normal();
  return xyz;
}

}  // namespace sspc::test
