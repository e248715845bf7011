// Morton permutation: the Z-order on a known lattice, a valid permutation,
// stable ties.
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include <catch2/catch.hpp>

#include "engine/metrics/spatial_order.hpp"
#include "tests/metrics/test_clouds.hpp"

using sspc::engine::gather_triples;
using sspc::engine::morton_order;

TEST_CASE("Morton order of a 2x2x2 lattice interleaves x, then y, then z", "[metrics][order]") {
  // Listed in reverse Z-order: point i has x = bit 0, y = bit 1, z = bit 2 of 7 - i.
  std::vector<double> xyz;
  for (int i = 7; i >= 0; --i) xyz.insert(xyz.end(), {double(i & 1), double(i >> 1 & 1), double(i >> 2 & 1)});
  REQUIRE(morton_order(xyz) == std::vector<std::uint32_t>{7, 6, 5, 4, 3, 2, 1, 0});
}

TEST_CASE("Morton order distinguishes fine cells and keeps equal keys in index order",
          "[metrics][order]") {
  // Along x only, spread over 2^21 cells: the order is the order of x.
  const std::vector<double> line = {5, 0, 0, 1, 0, 0, 4, 0, 0, 0, 0, 0, 4.000001, 0, 0, 2, 0, 0};
  REQUIRE(morton_order(line) == std::vector<std::uint32_t>{3, 1, 5, 2, 4, 0});
  const std::vector<double> same = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  REQUIRE(morton_order(same) == std::vector<std::uint32_t>{0, 1, 2});
  REQUIRE(morton_order(std::vector<double>{}).empty());
}

TEST_CASE("Morton order is a permutation and gathering follows it", "[metrics][order]") {
  sspc::test::SplitMix64 rng(9);
  std::vector<double> xyz;
  std::vector<float> normals;
  for (int i = 0; i < 5000; ++i) {
    for (int c = 0; c < 3; ++c) xyz.push_back(rng.uniform(-1e3, 1e3));
    for (int c = 0; c < 3; ++c) normals.push_back(static_cast<float>(i * 3 + c));
  }
  const std::vector<std::uint32_t> order = morton_order(xyz);
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::uint32_t> identity(5000);
  std::iota(identity.begin(), identity.end(), 0u);
  REQUIRE(sorted == identity);
  REQUIRE(order != identity);
  const std::vector<double> gathered = gather_triples(xyz, order);
  const std::vector<float> gathered_normals = gather_triples(normals, order);
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::size_t c = 0; c < 3; ++c) {
      REQUIRE(gathered[3 * i + c] == xyz[3 * order[i] + c]);
      REQUIRE(gathered_normals[3 * i + c] == normals[3 * order[i] + c]);
    }
}
