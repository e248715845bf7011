// PointKdTree against brute force: radius_search, count_within, any_within and
// knn_search over random clouds with exact duplicates, on an empty tree, and
// on a lattice where neighbours sit exactly on the query radius.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/geometry/kd_tree.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {

using sspc::engine::PointKdTree;
using sspc::test::CloudRng;
using Neighbors = std::vector<std::pair<std::uint32_t, double>>;

// Same summation order as the tree's L2 adaptor, so distances compare exactly.
double squared_distance(const std::vector<double>& xyz, std::size_t i, const double* q) {
  const double dx = q[0] - xyz[3 * i], dy = q[1] - xyz[3 * i + 1], dz = q[2] - xyz[3 * i + 2];
  return dx * dx + dy * dy + dz * dz;
}

std::vector<std::uint32_t> brute_within(const std::vector<double>& xyz, const double* q,
                                        double radius) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < xyz.size() / 3; ++i)
    if (squared_distance(xyz, i, q) <= radius * radius) out.push_back(static_cast<std::uint32_t>(i));
  return out;
}

std::vector<std::uint32_t> sorted_indices(const Neighbors& found) {
  std::vector<std::uint32_t> out;
  for (const auto& [i, d] : found) out.push_back(i);
  std::sort(out.begin(), out.end());
  return out;
}

// 1500 random points in the unit cube, then 300 exact copies of some of them.
std::vector<double> cloud_with_duplicates(CloudRng& rng) {
  std::vector<double> xyz = sspc::test::uniform_box(1500, 1.0, rng);
  for (int k = 0; k < 300; ++k) {
    const std::size_t i = rng.below(1500);
    xyz.insert(xyz.end(), {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
  }
  return xyz;
}

// Queries: every 7th cloud point (hits duplicates) and random positions,
// some outside the cube.
std::vector<double> queries_for(const std::vector<double>& xyz, CloudRng& rng) {
  std::vector<double> q;
  for (std::size_t i = 0; i < xyz.size() / 3; i += 7) q.insert(q.end(), &xyz[3 * i], &xyz[3 * i] + 3);
  for (int k = 0; k < 200; ++k)
    for (int a = 0; a < 3; ++a) q.push_back(rng.uniform(-0.2, 1.2));
  return q;
}

}  // namespace

TEST_CASE("radius_search and count_within match brute force", "[geometry][kd_tree]") {
  CloudRng rng(11);
  const std::vector<double> xyz = cloud_with_duplicates(rng);
  const PointKdTree tree(xyz);
  REQUIRE(tree.size() == 1800);
  const std::vector<double> queries = queries_for(xyz, rng);
  Neighbors found;
  std::size_t total = 0;
  for (double radius : {1e-3, 0.03, 0.1, 0.35}) {
    for (std::size_t k = 0; k < queries.size(); k += 3) {
      const double* q = &queries[k];
      tree.radius_search(q, radius, found);
      const std::vector<std::uint32_t> expected = brute_within(xyz, q, radius);
      REQUIRE(sorted_indices(found) == expected);
      for (const auto& [i, d] : found) REQUIRE(d == squared_distance(xyz, i, q));
      REQUIRE(tree.count_within(q, radius) == expected.size());
      REQUIRE(tree.any_within(q, radius) == !expected.empty());
      total += expected.size();
    }
  }
  CHECK(total > 10000);  // the radii were not all trivially empty
}

TEST_CASE("radius_search replaces the previous results", "[geometry][kd_tree]") {
  CloudRng rng(12);
  const std::vector<double> xyz = sspc::test::uniform_box(500, 1.0, rng);
  const PointKdTree tree(xyz);
  Neighbors found(5, {999u, -1.0});
  const double far[3] = {10, 10, 10};
  tree.radius_search(far, 0.5, found);
  CHECK(found.empty());
}

TEST_CASE("knn_search matches brute force, duplicates included", "[geometry][kd_tree]") {
  CloudRng rng(13);
  const std::vector<double> xyz = cloud_with_duplicates(rng);
  const PointKdTree tree(xyz);
  const std::vector<double> queries = queries_for(xyz, rng);
  const std::size_t n = tree.size();
  std::vector<double> all(n);
  for (std::size_t k : {std::size_t{1}, std::size_t{2}, std::size_t{17}, std::size_t{64}}) {
    std::vector<std::uint32_t> idx(k);
    std::vector<double> dist(k);
    for (std::size_t qi = 0; qi < queries.size(); qi += 3) {
      const double* q = &queries[qi];
      REQUIRE(tree.knn_search(q, k, idx.data(), dist.data()) == k);
      for (std::size_t i = 0; i < n; ++i) all[i] = squared_distance(xyz, i, q);
      std::vector<double> sorted = all;
      std::sort(sorted.begin(), sorted.end());
      std::vector<std::uint32_t> seen(idx);
      std::sort(seen.begin(), seen.end());
      REQUIRE(std::adjacent_find(seen.begin(), seen.end()) == seen.end());
      for (std::size_t j = 0; j < k; ++j) {
        // Ties may pick different indices, so compare distances, and check
        // each reported distance belongs to its index.
        REQUIRE(dist[j] == sorted[j]);
        REQUIRE(dist[j] == all[idx[j]]);
      }
    }
  }
}

TEST_CASE("knn_search with k above the size returns every point", "[geometry][kd_tree]") {
  CloudRng rng(14);
  const std::vector<double> xyz = sspc::test::uniform_box(5, 1.0, rng);
  const PointKdTree tree(xyz);
  std::vector<std::uint32_t> idx(9);
  std::vector<double> dist(9);
  const double q[3] = {0.5, 0.5, 0.5};
  REQUIRE(tree.knn_search(q, 9, idx.data(), dist.data()) == 5);
  std::vector<std::uint32_t> got(idx.begin(), idx.begin() + 5);
  std::sort(got.begin(), got.end());
  CHECK(got == std::vector<std::uint32_t>{0, 1, 2, 3, 4});
  CHECK(std::is_sorted(dist.begin(), dist.begin() + 5));
  CHECK(tree.knn_search(q, 0, idx.data(), dist.data()) == 0);
}

TEST_CASE("an empty tree answers every query with nothing", "[geometry][kd_tree]") {
  const std::vector<double> none;
  const PointKdTree tree(none);
  CHECK(tree.size() == 0);
  const double q[3] = {0, 0, 0};
  Neighbors found(3, {1u, 1.0});
  tree.radius_search(q, 1.0, found);
  CHECK(found.empty());
  CHECK(tree.count_within(q, 1.0) == 0);
  CHECK_FALSE(tree.any_within(q, 1.0));
  std::uint32_t idx[4];
  double dist[4];
  CHECK(tree.knn_search(q, 4, idx, dist) == 0);
}

TEST_CASE("a single point is found by itself", "[geometry][kd_tree]") {
  const std::vector<double> one{0.25, -1.5, 3.0};
  const PointKdTree tree(one);
  Neighbors found;
  tree.radius_search(one.data(), 0.1, found);
  REQUIRE(found.size() == 1);
  CHECK(found[0] == std::pair<std::uint32_t, double>{0u, 0.0});
  std::uint32_t idx = 7;
  double dist = -1;
  CHECK(tree.knn_search(one.data(), 1, &idx, &dist) == 1);
  CHECK(idx == 0);
  CHECK(dist == 0.0);
}

// The header promises an inclusive radius, although nanoflann itself keeps
// only dist < radius^2: points exactly on the radius (and, at radius 0, the
// query point and its duplicates) must be found.
TEST_CASE("radius 0 finds the query point and its exact duplicates",
          "[geometry][kd_tree]") {
  std::vector<double> xyz{0, 0, 0, 1, 1, 1, 0, 0, 0, 2, 0, 0, 0, 0, 0};
  const PointKdTree tree(xyz);
  Neighbors found;
  tree.radius_search(xyz.data(), 0.0, found);
  CHECK(sorted_indices(found) == std::vector<std::uint32_t>{0, 2, 4});
  CHECK(tree.count_within(xyz.data(), 0.0) == 3);
}

TEST_CASE("neighbours exactly on the radius are included",
          "[geometry][kd_tree]") {
  // Integer lattice: the 6 axis neighbours of a node are at distance 1
  // exactly, and 1.0 * 1.0 is exact, so the inclusive answer is 7 points.
  const std::vector<double> xyz = sspc::test::grid_plane(5, 5, 1.0);
  std::vector<double> cube;
  for (int z = 0; z < 3; ++z)
    for (std::size_t i = 0; i < xyz.size(); i += 3) cube.insert(cube.end(), {xyz[i], xyz[i + 1], double(z)});
  const PointKdTree tree(cube);
  const double q[3] = {2, 2, 1};
  Neighbors found;
  tree.radius_search(q, 1.0, found);
  CHECK(found.size() == brute_within(cube, q, 1.0).size());
  CHECK(found.size() == 7);
  CHECK(tree.count_within(q, 1.0) == 7);
}
