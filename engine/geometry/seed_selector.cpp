#include "engine/geometry/seed_selector.hpp"

#include <algorithm>
#include <numeric>
#include <utility>

namespace sspc::engine {

namespace {

// Visiting points in a scrambled but deterministic order gives a more even,
// Poisson-disc-like cover than the file order, whose scan lines would bias
// the seeds into rows.
std::vector<std::uint32_t> visiting_order(std::size_t n) {
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (std::size_t i = n; i > 1; --i) {
    state ^= state >> 12;
    state ^= state << 25;
    state ^= state >> 27;
    const std::uint64_t r = state * 0x2545F4914F6CDD1Dull;
    std::swap(order[i - 1], order[(r >> 11) % i]);
  }
  return order;
}

}  // namespace

SeedSelection SeedSelector::select(std::span<const double> xyz, const PointHashGrid& grid,
                                   std::size_t candidates) const {
  const std::size_t n = grid.size();
  candidates = std::min(candidates, n);
  SeedSelection result;
  result.covered.assign(n, 0);
  std::vector<std::uint8_t> rejected(n, 0);
  std::vector<std::uint32_t> neighbors;
  for (std::uint32_t i : visiting_order(candidates)) {
    if (result.covered[i] || rejected[i]) continue;
    neighbors.clear();
    grid.for_each_within(&xyz[3 * std::size_t{i}], radius_, [&](std::uint32_t j) { neighbors.push_back(j); });
    if (neighbors.size() < static_cast<std::size_t>(min_neighbors_)) {
      rejected[i] = 1;
      continue;
    }
    result.seeds.push_back(i);
    for (std::uint32_t j : neighbors) result.covered[j] = 1;
  }
  for (std::size_t i = 0; i < candidates; ++i) result.uncovered += !result.covered[i];
  return result;
}

}  // namespace sspc::engine
