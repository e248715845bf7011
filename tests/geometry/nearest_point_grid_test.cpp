// NearestPointGrid against PointKdTree: where the grid answers, the tree's
// point; where several points share the nearest distance, no answer, so the
// tree's choice among equals stands (the transfer's bytes rest on both). On
// scattered clouds, on clouds made mostly of copies on a coarse grid (many
// queries equally far from several points), on the cloud's own points as
// queries, on queries far outside, and on degenerate extents.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/nearest_point_grid.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {

using sspc::engine::NearestPointGrid;
using sspc::engine::PointKdTree;
using sspc::test::CloudRng;

struct Answers {
  std::size_t answered = 0;  // by the grid
  std::size_t tied = 0;      // queries whose nearest distance two points share
};

// REQUIREs, for every query, the k-d tree's point where the grid answers,
// and no answer where the nearest distance is shared.
Answers check_against_tree(const std::vector<double>& points, const std::vector<double>& queries) {
  const PointKdTree reference(points);
  const NearestPointGrid grid(points);
  REQUIRE(grid.size() == points.size() / 3);
  Answers a;
  for (std::size_t q = 0; q < queries.size() / 3; ++q) {
    INFO("query " << q << " at " << queries[3 * q] << " " << queries[3 * q + 1] << " " << queries[3 * q + 2]);
    std::uint32_t two[2];
    double two_distances[2];
    const std::size_t found = reference.knn_search(&queries[3 * q], 2, two, two_distances);
    const bool tie = found == 2 && two_distances[1] == two_distances[0];
    a.tied += tie;
    const std::optional<std::uint32_t> got = grid.sole_nearest(&queries[3 * q]);
    if (!got) continue;
    ++a.answered;
    REQUIRE_FALSE(tie);
    REQUIRE(*got == two[0]);
  }
  return a;
}

std::vector<double> scattered(std::size_t n, CloudRng& rng) {
  std::vector<double> xyz;
  for (std::size_t k = 0; k < n; ++k) xyz.insert(xyz.end(), {rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(0, 5)});
  return xyz;
}

// Points on a grid of unit steps, each written 1 to 4 times, in random
// order: equal distances everywhere.
std::vector<double> duplicated_grid(std::size_t side, CloudRng& rng) {
  std::vector<double> cells;
  for (std::size_t x = 0; x < side; ++x)
    for (std::size_t y = 0; y < side; ++y)
      for (std::uint64_t c = 0, copies = 1 + rng.below(4); c < copies; ++c)
        cells.insert(cells.end(), {double(x), double(y), double((x + y) % 3)});
  // A shuffle, so copies of one cell lie apart in the index order.
  for (std::size_t i = cells.size() / 3; i > 1; --i) {
    const std::size_t j = rng.below(i);
    for (int a = 0; a < 3; ++a) std::swap(cells[3 * (i - 1) + a], cells[3 * j + a]);
  }
  return cells;
}

}  // namespace

TEST_CASE("nearest-point grid: the k-d tree's nearest point on a scattered cloud", "[geometry][kdtree]") {
  CloudRng rng(11);
  const std::vector<double> points = scattered(20000, rng);
  const Answers a = check_against_tree(points, scattered(20000, rng));
  CHECK(a.answered > 19000);  // the grid answers nearly all
  CHECK(check_against_tree(points, points).answered == 20000);  // each point itself, at distance 0
  // Queries far outside the cloud's extent, on every side.
  std::vector<double> far;
  for (int k = 0; k < 200; ++k) far.insert(far.end(), {rng.uniform(-500, 500), rng.uniform(-500, 500), rng.uniform(-50, 50)});
  check_against_tree(points, far);
}

TEST_CASE("nearest-point grid: no answer where points share the nearest distance", "[geometry][kdtree]") {
  CloudRng rng(12);
  const std::vector<double> points = duplicated_grid(120, rng);
  // Queries on the grid (copies tie at 0), halfway between grid points
  // and anywhere.
  std::vector<double> queries = points;
  for (std::size_t k = 0; k < 20000; ++k) {
    const double x = double(rng.below(120)), y = double(rng.below(120));
    queries.insert(queries.end(), {x + 0.5, y, double(rng.below(3))});
    queries.insert(queries.end(), {x + 0.5, y + 0.5, double(rng.below(3))});
    queries.insert(queries.end(), {rng.uniform(-2, 122), rng.uniform(-2, 122), rng.uniform(-1, 3)});
  }
  const Answers a = check_against_tree(points, queries);
  INFO(a.tied << " of " << queries.size() / 3 << " queries with equal nearest distances, " << a.answered << " answered");
  CHECK(a.tied > queries.size() / 3 / 2);
  CHECK(a.answered > 0);
}

TEST_CASE("nearest-point grid: one point, every point the same, a vertical line, a flat line", "[geometry][kdtree]") {
  CHECK(check_against_tree({1, 2, 3}, {0, 0, 0, 1, 2, 3, 5, 5, 5}).answered == 3);
  std::vector<double> same;
  for (int k = 0; k < 100; ++k) same.insert(same.end(), {4, 4, 4});
  CHECK(check_against_tree(same, {4, 4, 4, 0, 0, 0, 4, 4, 4.5}).answered == 0);
  std::vector<double> vertical, flat;
  for (int k = 0; k < 1000; ++k) {
    vertical.insert(vertical.end(), {7, -3, 0.01 * k});
    flat.insert(flat.end(), {0.37 * k, 2, 5});
  }
  CloudRng rng(13);
  std::vector<double> queries;
  for (int k = 0; k < 2000; ++k) queries.insert(queries.end(), {rng.uniform(-10, 400), rng.uniform(-5, 5), rng.uniform(-1, 11)});
  CHECK(check_against_tree(vertical, queries).answered > 1000);
  CHECK(check_against_tree(flat, queries).answered > 1000);
  CHECK(NearestPointGrid(std::vector<double>{}).sole_nearest(queries.data()) == std::nullopt);
}
