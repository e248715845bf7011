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
#include "tests/geometry/nearest_test_support.hpp"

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
    const sspc::test::TreeNearest expected = sspc::test::tree_nearest(reference, &queries[3 * q]);
    a.tied += expected.tied;
    const std::optional<std::uint32_t> got = grid.sole_nearest(&queries[3 * q]);
    if (!got) continue;
    ++a.answered;
    REQUIRE_FALSE(expected.tied);
    REQUIRE(*got == expected.index);
  }
  return a;
}

}  // namespace

TEST_CASE("nearest-point grid: the k-d tree's nearest point on a scattered cloud", "[geometry][kdtree]") {
  CloudRng rng(11);
  const std::vector<double> points = sspc::test::scattered_points(20000, rng);
  const Answers a = check_against_tree(points, sspc::test::scattered_points(20000, rng));
  CHECK(a.answered > 19000);  // the grid answers nearly all
  CHECK(check_against_tree(points, points).answered == 20000);  // each point itself, at distance 0
  // Queries far outside the cloud's extent, on every side.
  std::vector<double> far;
  for (int k = 0; k < 200; ++k) far.insert(far.end(), {rng.uniform(-500, 500), rng.uniform(-500, 500), rng.uniform(-50, 50)});
  check_against_tree(points, far);
}

TEST_CASE("nearest-point grid: no answer where points share the nearest distance", "[geometry][kdtree]") {
  CloudRng rng(12);
  const std::vector<double> points = sspc::test::copies_on_lattice(120, 1, rng);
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
