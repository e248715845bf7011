// NearestPoints against brute force and the k-d tree: the same distances
// whether the grid or the tree answers, ties in index order from the grid,
// and the tree built only when a point's neighbours lie beyond the grid's
// reach.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/nearest_points.hpp"
#include "engine/geometry/point_hash_grid.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {

using sspc::engine::NearestPoints;
using sspc::engine::PointHashGrid;
using sspc::engine::PointKdTree;
using sspc::test::CloudRng;

// A sheet of `n` points in the unit square, a few of them doubled.
std::vector<double> sheet(std::size_t n, CloudRng& rng) {
  std::vector<double> xyz;
  for (std::size_t k = 0; k < n; ++k) xyz.insert(xyz.end(), {rng.uniform(), rng.uniform(), 0.01 * rng.uniform()});
  for (std::size_t k = 0; k < n / 10; ++k) xyz.insert(xyz.end(), {xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]});
  return xyz;
}

// Searches the k nearest of every stride-th point; the squared distances
// match the tree's.
void check_against_tree(NearestPoints& nearest, const std::vector<double>& xyz, std::size_t k,
                        std::size_t stride = 1) {
  const PointKdTree tree(xyz);
  std::vector<std::uint32_t> got(k), want(k);
  std::vector<double> got_sq(k), want_sq(k);
  for (std::size_t i = 0; i < xyz.size() / 3; i += stride) {
    const double* q = &xyz[3 * i];
    const std::size_t n = nearest.search(q, k, got.data(), got_sq.data());
    REQUIRE(n == tree.knn_search(q, k, want.data(), want_sq.data()));
    for (std::size_t j = 0; j < n; ++j) {
      REQUIRE(got_sq[j] == want_sq[j]);
      const double* p = &xyz[3 * std::size_t{got[j]}];
      const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
      REQUIRE(dx * dx + dy * dy + dz * dz == got_sq[j]);
    }
  }
}

}  // namespace

TEST_CASE("nearest points from the grid match the tree without building it", "[geometry][nearest]") {
  CloudRng rng(31);
  const std::vector<double> xyz = sheet(20000, rng);
  const PointHashGrid grid(xyz, 0.02);
  NearestPoints nearest(xyz, grid);
  check_against_tree(nearest, xyz, 17, 100);
  CHECK_FALSE(nearest.built_tree());
}

TEST_CASE("searches that find more points than the cloud holds move to the tree", "[geometry][nearest]") {
  CloudRng rng(33);
  const std::vector<double> xyz = sheet(3000, rng);
  const PointHashGrid grid(xyz, 0.05);
  NearestPoints nearest(xyz, grid);
  check_against_tree(nearest, xyz, 17);  // every point: 17 found each at the least
  CHECK(nearest.built_tree());
}

TEST_CASE("a point far from the rest makes the tree, and the answers stay exact", "[geometry][nearest]") {
  CloudRng rng(32);
  std::vector<double> xyz = sheet(6000, rng);
  xyz.insert(xyz.end(), {40.0, -25.0, 3.0});  // point 6600
  const PointHashGrid grid(xyz, 0.05);
  NearestPoints nearest(xyz, grid);
  check_against_tree(nearest, xyz, 6, 50);
  CHECK(nearest.built_tree());
}

TEST_CASE("one point a few hundred cells' reach from the rest is answered by the grid", "[geometry][nearest]") {
  // Its search reads about 40,000 cells, more than the cloud's 22,000
  // points, and less than the tree would cost.
  CloudRng rng(34);
  std::vector<double> xyz = sheet(20000, rng);
  xyz.insert(xyz.end(), {1.5, 0.5, 0.0});  // 0.5 from the sheet: within 16 cells of 0.04
  const PointHashGrid grid(xyz, 0.02);
  NearestPoints nearest(xyz, grid);
  const std::size_t far = xyz.size() / 3 - 1;
  std::vector<std::uint32_t> got(6);
  std::vector<double> got_sq(6);
  REQUIRE(nearest.search(&xyz[3 * far], 6, got.data(), got_sq.data()) == 6);
  CHECK(got[0] == far);
  CHECK(got_sq[1] >= 0.25);
  CHECK_FALSE(nearest.built_tree());
  check_against_tree(nearest, xyz, 17, 100);
  CHECK_FALSE(nearest.built_tree());
}

TEST_CASE("equal distances come in index order from the grid", "[geometry][nearest]") {
  // A lattice of step 1: a point's 6 face neighbours are all 1 away.
  std::vector<double> xyz;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) xyz.insert(xyz.end(), {double(i), double(j), double(k)});
  const PointHashGrid grid(xyz, 2.0);
  NearestPoints nearest(xyz, grid);
  const std::size_t centre = 2 * 25 + 2 * 5 + 2;
  std::vector<std::uint32_t> got(7);
  std::vector<double> got_sq(7);
  REQUIRE(nearest.search(&xyz[3 * centre], 7, got.data(), got_sq.data()) == 7);
  CHECK(got[0] == centre);
  CHECK(std::is_sorted(got.begin() + 1, got.end()));
  CHECK(std::all_of(got_sq.begin() + 1, got_sq.end(), [](double d) { return d == 1.0; }));
  CHECK_FALSE(nearest.built_tree());
}

TEST_CASE("fewer points than asked: all of them, from the tree", "[geometry][nearest]") {
  const std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 2, 0};
  const PointHashGrid grid(xyz, 1.0);
  NearestPoints nearest(xyz, grid);
  std::vector<std::uint32_t> got(5);
  std::vector<double> got_sq(5);
  CHECK(nearest.search(&xyz[0], 5, got.data(), got_sq.data()) == 3);
  CHECK(got_sq[2] == 4.0);
  CHECK(nearest.search(&xyz[0], 0, got.data(), got_sq.data()) == 0);
  const std::vector<double> none;
  const PointHashGrid empty(none, 1.0);
  NearestPoints nothing(none, empty);
  CHECK(nothing.search(&xyz[0], 3, got.data(), got_sq.data()) == 0);
}
