#pragma once
// Shared by the tests of the order of points: a cloud's points in another
// order, each with its normal and attributes. Only io/ types, so the
// bucketing tests and the pipeline tests can both use it.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "io/point_block.hpp"

namespace sspc::test {

// `points` with points [first, last) in a random order (seeded).
inline io::PointBlock shuffled(io::PointBlock points, std::size_t first, std::size_t last, std::uint32_t seed) {
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937 rng(seed);
  std::shuffle(order.begin() + static_cast<std::ptrdiff_t>(first), order.begin() + static_cast<std::ptrdiff_t>(last),
               rng);
  points.reorder(order);
  return points;
}

}  // namespace sspc::test
