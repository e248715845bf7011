// PartialKdTree against PointKdTree: the same point for every query, above
// all where several points are equally near (the attribute transfer's bytes
// rest on which of them is chosen). Clouds of copies on a lattice, queries
// halfway between lattice points and on them, a cloud given in a random
// order, one along a line (splits on a single axis, equal coordinates), and
// queries far outside. One tree answers each whole set, so nodes split for
// earlier queries serve later ones as the whole tree's would.
#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/partial_kd_tree.hpp"
#include "error/error.hpp"
#include "tests/geometry/nearest_test_support.hpp"

namespace {

using sspc::engine::PartialKdTree;
using sspc::engine::PointKdTree;
using sspc::test::CloudRng;

struct Agreement {
  std::size_t tied = 0;  // queries the whole tree answers among equally near points
};

// REQUIREs the whole tree's point for every query, in the order given.
Agreement check_against_tree(const std::vector<double>& points, const std::vector<double>& queries) {
  const PointKdTree whole(points);
  PartialKdTree partial(points);
  Agreement a;
  for (std::size_t q = 0; q < queries.size() / 3; ++q) {
    INFO("query " << q << " at " << queries[3 * q] << " " << queries[3 * q + 1] << " " << queries[3 * q + 2]);
    const sspc::test::TreeNearest expected = sspc::test::tree_nearest(whole, &queries[3 * q]);
    a.tied += expected.tied;
    REQUIRE(partial.nearest(&queries[3 * q]) == expected.index);
  }
  return a;
}

// Queries on lattice points, on halves and quarters between them, and
// scattered: most are equally near two or more points.
std::vector<double> lattice_queries(std::size_t side, std::size_t count, CloudRng& rng) {
  std::vector<double> q;
  const double steps[] = {0, 0.25, 0.5, 0.75};
  for (std::size_t k = 0; k < count; ++k) {
    const double x = double(rng.below(side)) + steps[rng.below(4)];
    const double y = double(rng.below(side)) + steps[rng.below(4)];
    q.insert(q.end(), {x, y, double(rng.below(3)) + steps[rng.below(4)]});
  }
  for (std::size_t k = 0; k < count / 4; ++k)
    q.insert(q.end(), {rng.uniform(-1, double(side)), rng.uniform(-1, double(side)), rng.uniform(-1, 3)});
  return q;
}

}  // namespace

TEST_CASE("partial k-d tree: the whole tree's choice among equally near copies", "[geometry][kdtree]") {
  CloudRng rng(5);
  for (const std::size_t side : {3, 20, 70}) {
    INFO("lattice side " << side);
    const std::vector<double> points = sspc::test::copies_on_lattice(side, 7, rng);
    const Agreement a = check_against_tree(points, lattice_queries(side, 3000, rng));
    CHECK(a.tied > 1000);  // the case it exists for
  }
}

TEST_CASE("partial k-d tree: scattered points, the cloud's own points and far queries", "[geometry][kdtree]") {
  CloudRng rng(17);
  const std::vector<double> points = sspc::test::scattered_points(30000, rng);
  std::vector<double> queries(points.begin(), points.begin() + 3 * 2000);
  for (int k = 0; k < 2000; ++k)
    queries.insert(queries.end(), {rng.uniform(-60, 60), rng.uniform(-60, 60), rng.uniform(-2, 7)});
  for (int k = 0; k < 50; ++k)
    queries.insert(queries.end(), {rng.uniform(-1e4, 1e4), rng.uniform(-1e4, 1e4), rng.uniform(-1e4, 1e4)});
  check_against_tree(points, queries);
}

TEST_CASE("partial k-d tree: points along a line, many at one coordinate", "[geometry][kdtree]") {
  CloudRng rng(23);
  std::vector<double> points;
  for (int k = 0; k < 5000; ++k) points.insert(points.end(), {double(rng.below(40)) * 0.5, 2.0, 1.0});
  std::vector<double> queries;
  for (int k = 0; k < 2000; ++k) queries.insert(queries.end(), {rng.uniform(-2, 22), rng.uniform(1, 3), 1.0});
  const Agreement a = check_against_tree(points, queries);
  CHECK(a.tied > 1000);
  // A cloud of one point and of a single leaf: no split at all.
  check_against_tree({1, 2, 3}, queries);
  check_against_tree(std::vector<double>(points.begin(), points.begin() + 3 * 20), queries);
}

TEST_CASE("partial k-d tree: no points or a partial point is refused", "[geometry][kdtree]") {
  CHECK_THROWS_AS(PartialKdTree(std::vector<double>{}), sspc::Error);
  CHECK_THROWS_AS(PartialKdTree(std::vector<double>{1, 2}), sspc::Error);
}
