#include "engine/codec/lattice_thinning.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace sspc::engine {

namespace {

constexpr double kMaxExactCell = 4503599627370496.0;  // 2^52

struct LatticeCell {
  std::array<std::int64_t, 3> index;
  double centre_distance_sq;
};

}  // namespace

void thin_on_lattice(std::vector<double>& xyz, std::size_t first, double step) {
  const std::size_t begin = first, count = xyz.size() / 3 - begin;
  if (count < 2) return;
  std::vector<LatticeCell> cells(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double* p = &xyz[3 * (begin + i)];
    double d_sq = 0;
    for (int a = 0; a < 3; ++a) {
      const double c = std::floor(p[a] / step);
      if (!(std::abs(c) < kMaxExactCell)) return;
      cells[i].index[a] = static_cast<std::int64_t>(c);
      const double d = p[a] - (c + 0.5) * step;
      d_sq += d * d;
    }
    cells[i].centre_distance_sq = d_sq;
  }
  std::vector<std::uint32_t> order(count);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (cells[a].index != cells[b].index) return cells[a].index < cells[b].index;
    if (cells[a].centre_distance_sq != cells[b].centre_distance_sq)
      return cells[a].centre_distance_sq < cells[b].centre_distance_sq;
    return a < b;
  });
  std::vector<std::uint32_t> kept;
  for (std::size_t k = 0; k < count; ++k)
    if (k == 0 || cells[order[k]].index != cells[order[k - 1]].index) kept.push_back(order[k]);
  std::sort(kept.begin(), kept.end());  // back in their decoded order
  std::size_t out = 3 * begin;
  for (const std::uint32_t i : kept) {
    for (int a = 0; a < 3; ++a) xyz[out + a] = xyz[3 * (begin + i) + a];
    out += 3;
  }
  xyz.resize(out);
}

}  // namespace sspc::engine
