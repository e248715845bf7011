#include "engine/geometry/seed_selector.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <utility>

namespace sspc::engine {

namespace {

std::uint64_t bit_reversed(std::uint64_t v) {
  v = (v >> 1 & 0x5555555555555555ull) | (v & 0x5555555555555555ull) << 1;
  v = (v >> 2 & 0x3333333333333333ull) | (v & 0x3333333333333333ull) << 2;
  v = (v >> 4 & 0x0F0F0F0F0F0F0F0Full) | (v & 0x0F0F0F0F0F0F0F0Full) << 4;
  v = (v >> 8 & 0x00FF00FF00FF00FFull) | (v & 0x00FF00FF00FF00FFull) << 8;
  v = (v >> 16 & 0x0000FFFF0000FFFFull) | (v & 0x0000FFFF0000FFFFull) << 16;
  return v >> 32 | v << 32;
}

// The points in bit-reversed order of their indices: after 2^k visits,
// one point of each of 2^k equal runs of the index order. A tile's points
// come sorted by Morton cell (canonical_order.hpp), where a run is a
// compact block of space, so the first seeds spread over the whole tile
// and later ones fill what is left: a stratified draw where a scrambled
// order is a random one, and one the point set alone decides. On the tuning half of
// bench/clouds-split.txt it gave 2.3 % less BD-rate near the noise floor
// than a scramble of the same canonical order (docs/results.md).
std::vector<std::uint32_t> visiting_order(std::size_t n) {
  std::vector<std::uint32_t> order;
  order.reserve(n);
  const int bits = n > 1 ? std::bit_width(n - 1) : 0;
  const std::uint64_t span = std::uint64_t{1} << bits;
  for (std::uint64_t j = 0; j < span; ++j) {
    const std::uint64_t i = bits ? bit_reversed(j) >> (64 - bits) : 0;
    if (i < n) order.push_back(static_cast<std::uint32_t>(i));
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
    grid.gather_within(&xyz[3 * std::size_t{i}], radius_, neighbors);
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
