#include "bench/lattice/lattice_sets.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace sspc::bench {
namespace {

LatticeSet merged(std::vector<engine::LatticeCell> cells, std::uint64_t input_points) {
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  std::uint32_t largest = 0;
  for (const auto& c : cells) largest = std::max({largest, c[0], c[1], c[2]});
  LatticeSet set;
  set.depth = std::bit_width(largest);
  set.cells = std::move(cells);
  set.input_points = input_points;
  return set;
}

}  // namespace

LatticeSet uniform_cells(std::uint64_t count, int depth, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::uint32_t mask = (std::uint32_t{1} << depth) - 1;
  std::vector<engine::LatticeCell> cells;
  while (cells.size() < count) {
    for (std::uint64_t i = cells.size(); i < count; ++i) {
      cells.push_back({static_cast<std::uint32_t>(rng()) & mask, static_cast<std::uint32_t>(rng()) & mask,
                       static_cast<std::uint32_t>(rng()) & mask});
    }
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  }
  LatticeSet set;
  set.cells = std::move(cells);
  set.depth = depth;
  set.input_points = count;
  return set;
}

LatticeSet quantise(const std::vector<double>& xyz, const double origin[3], double step) {
  std::vector<engine::LatticeCell> cells;
  cells.reserve(xyz.size() / 3);
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) {
    engine::LatticeCell c{};
    for (int a = 0; a < 3; ++a) {
      const double at = std::floor((xyz[i + a] - origin[a]) / step);
      c[a] = static_cast<std::uint32_t>(std::clamp(at, 0.0, double{engine::kMaxLatticeCoordinate}));
    }
    cells.push_back(c);
  }
  return merged(std::move(cells), xyz.size() / 3);
}

namespace {

// `samples` points from sample(unit, gauss), unit uniform in [0, 1) and
// gauss normal with sigma `noise`, both drawn from one seeded generator.
template <class Sample>
std::vector<double> sampled(std::uint64_t samples, double noise, std::uint64_t seed, Sample&& sample) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, noise);
  const auto unit = [&] { return uniform(rng); };
  const auto gauss = [&] { return normal(rng); };
  std::vector<double> xyz;
  xyz.reserve(3 * samples);
  for (std::uint64_t i = 0; i < samples; ++i) {
    const std::array<double, 3> p = sample(unit, gauss);
    xyz.insert(xyz.end(), p.begin(), p.end());
  }
  return xyz;
}

}  // namespace

LatticeSet noisy_plane(std::uint64_t samples, double noise, double step, std::uint64_t seed) {
  const std::vector<double> xyz = sampled(samples, noise, seed, [](auto& unit, auto& gauss) {
    const double x = unit(), y = unit();
    return std::array<double, 3>{x, y, 0.3 * x + 0.2 * y + gauss()};
  });
  const double origin[3] = {0.0, 0.0, -1.0};
  return quantise(xyz, origin, step);
}

LatticeSet noisy_sphere(std::uint64_t samples, double noise, double step, std::uint64_t seed) {
  const std::vector<double> xyz = sampled(samples, noise, seed, [](auto& unit, auto& gauss) {
    const double z = 2 * unit() - 1, phi = 2 * std::numbers::pi * unit();
    const double r = std::sqrt(1 - z * z), radius = 1 + gauss();
    return std::array<double, 3>{radius * r * std::cos(phi), radius * r * std::sin(phi), radius * z};
  });
  const double origin[3] = {-1.5, -1.5, -1.5};
  return quantise(xyz, origin, step);
}

LatticeSet height_field_cells(std::uint64_t count) {
  const auto side = static_cast<std::uint32_t>(std::max(1.0, std::round(std::sqrt(static_cast<double>(count)))));
  const double amplitude = side / 8.0, wavelength = side / 6.0;
  std::vector<engine::LatticeCell> cells;
  cells.reserve(std::uint64_t{side} * side);
  for (std::uint32_t x = 0; x < side; ++x) {
    for (std::uint32_t y = 0; y < side; ++y) {
      const double z = side / 2.0 + amplitude * std::sin(x / wavelength) * std::cos(y / (1.3 * wavelength));
      cells.push_back({x, y, static_cast<std::uint32_t>(z)});
    }
  }
  return merged(std::move(cells), std::uint64_t{side} * side);
}

LatticeSet quantised_cloud(const io::PointBlock& points, double grid_bits) {
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::numeric_limits<double>::infinity();
    hi[a] = -lo[a];
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], points.xyz[3 * i + a]);
      hi[a] = std::max(hi[a], points.xyz[3 * i + a]);
    }
  }
  const double side = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double step = side / std::exp2(grid_bits);
  LatticeSet set = quantise(points.xyz, lo, step);
  // The largest coordinate lands on 2^b exactly; it joins the last cell.
  const auto limit = static_cast<std::uint32_t>(std::ceil(grid_bits));
  const std::uint32_t top = (std::uint32_t{1} << limit) - 1;
  for (auto& c : set.cells)
    for (auto& v : c) v = std::min(v, top);
  std::sort(set.cells.begin(), set.cells.end());
  set.cells.erase(std::unique(set.cells.begin(), set.cells.end()), set.cells.end());
  set.depth = static_cast<int>(limit);
  return set;
}

}  // namespace sspc::bench
