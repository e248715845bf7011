#pragma once
// What the nearest-point structures' tests share: clouds full of ties
// (copies on a lattice, shuffled so copies lie apart in index order),
// scattered clouds, and the k-d tree's answer with whether it was a tie.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/geometry/kd_tree.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace sspc::test {

// A random order of the points (Fisher-Yates on triples).
inline void shuffle_points(std::vector<double>& xyz, CloudRng& rng) {
  for (std::size_t i = xyz.size() / 3; i > 1; --i) {
    const std::size_t j = rng.below(i);
    for (int a = 0; a < 3; ++a) std::swap(xyz[3 * (i - 1) + a], xyz[3 * j + a]);
  }
}

// A side x side lattice of unit steps at height (x * x_weight + y) mod 3,
// each point written 1 to 4 times, shuffled: equal distances everywhere.
inline std::vector<double> copies_on_lattice(std::size_t side, std::size_t x_weight, CloudRng& rng) {
  std::vector<double> xyz;
  for (std::size_t x = 0; x < side; ++x)
    for (std::size_t y = 0; y < side; ++y)
      for (std::uint64_t c = 0, copies = 1 + rng.below(4); c < copies; ++c)
        xyz.insert(xyz.end(), {double(x), double(y), double((x * x_weight + y) % 3)});
  shuffle_points(xyz, rng);
  return xyz;
}

// n points uniform over a 100 x 100 x 5 box around the origin.
inline std::vector<double> scattered_points(std::size_t n, CloudRng& rng) {
  std::vector<double> xyz;
  for (std::size_t k = 0; k < n; ++k)
    xyz.insert(xyz.end(), {rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(0, 5)});
  return xyz;
}

struct TreeNearest {
  std::uint32_t index = 0;  // the tree's nearest point
  bool tied = false;        // a second point is exactly as near
};

inline TreeNearest tree_nearest(const engine::PointKdTree& tree, const double* query) {
  std::uint32_t two[2];
  double distances[2];
  const std::size_t found = tree.knn_search(query, 2, two, distances);
  return {two[0], found == 2 && distances[0] == distances[1]};
}

}  // namespace sspc::test
