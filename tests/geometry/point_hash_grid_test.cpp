// PointHashGrid against brute force: any_within, for_each_within (and gather_within),
// nearest_within, nearest_counted and nearest_one over random clouds with exact duplicates, queries on
// lattice points exactly one radius apart (cell borders), queries outside
// the cloud and wider than the cells, an empty grid, NaN queries, a cloud
// far from the origin, and a cloud so wide that its cells must widen to fit
// the key.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "engine/geometry/point_hash_grid.hpp"
#include "error/error.hpp"
#include "tests/backwards_runner.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {

using sspc::engine::PointHashGrid;
using sspc::test::CloudRng;

double squared_distance(const std::vector<double>& xyz, std::size_t i, const double* q) {
  const double dx = q[0] - xyz[3 * i], dy = q[1] - xyz[3 * i + 1], dz = q[2] - xyz[3 * i + 2];
  return dx * dx + dy * dy + dz * dz;
}

std::vector<std::uint32_t> brute_within(const std::vector<double>& xyz, const double* q, double radius) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < xyz.size() / 3; ++i)
    if (squared_distance(xyz, i, q) <= radius * radius) out.push_back(static_cast<std::uint32_t>(i));
  return out;
}

std::vector<std::uint32_t> grid_within(const PointHashGrid& grid, const double* q, double radius) {
  std::vector<std::uint32_t> out;
  grid.for_each_within(q, radius, [&](std::uint32_t i) { out.push_back(i); });
  std::sort(out.begin(), out.end());
  return out;
}

// The `count` nearest within radius by brute force, ties by index.
std::vector<std::uint32_t> brute_nearest(const std::vector<double>& xyz, const double* q, double radius,
                                         std::size_t count) {
  std::vector<std::uint32_t> within = brute_within(xyz, q, radius);
  std::stable_sort(within.begin(), within.end(), [&](std::uint32_t a, std::uint32_t b) {
    return squared_distance(xyz, a, q) < squared_distance(xyz, b, q);
  });
  within.resize(std::min(count, within.size()));
  return within;
}

void check_nearest(const PointHashGrid& grid, const std::vector<double>& xyz, const double* q, double radius,
                   std::size_t count) {
  std::vector<sspc::engine::Neighbour> found;
  const std::vector<std::uint32_t> expected = brute_nearest(xyz, q, radius, count);
  REQUIRE(grid.nearest_within(q, radius, count, found) == brute_within(xyz, q, radius).size());
  REQUIRE(found.size() == expected.size());
  for (std::size_t j = 0; j < expected.size(); ++j) {
    REQUIRE(found[j].index == expected[j]);
    REQUIRE(found[j].squared_distance == squared_distance(xyz, expected[j], q));
  }
  // nearest_counted gives the same neighbours, with how many lie within
  // and how many on the query itself (its copies).
  std::vector<sspc::engine::Neighbour> counted{{5, 1.0}};
  const PointHashGrid::WithinCount c = grid.nearest_counted(q, radius, count, counted);
  const std::vector<std::uint32_t> within = brute_within(xyz, q, radius);
  REQUIRE(c.within == within.size());
  REQUIRE(c.coincident == static_cast<std::size_t>(std::count_if(
                              within.begin(), within.end(), [&](std::uint32_t i) { return squared_distance(xyz, i, q) == 0; })));
  REQUIRE(counted.size() == found.size());
  for (std::size_t j = 0; j < found.size(); ++j) {
    REQUIRE(counted[j].index == found[j].index);
    REQUIRE(counted[j].squared_distance == found[j].squared_distance);
  }
  // nearest_one, which skips the cells too far to matter, agrees with the
  // nearest of all.
  const std::vector<std::uint32_t> nearest = brute_nearest(xyz, q, radius, 1);
  const std::optional<sspc::engine::Neighbour> one = grid.nearest_one(q, radius);
  REQUIRE(one.has_value() == !nearest.empty());
  if (one) {
    REQUIRE(one->index == nearest[0]);
    REQUIRE(one->squared_distance == squared_distance(xyz, nearest[0], q));
  }
}

// Every query answers as brute force does; returns how many points were found.
std::size_t check_queries(const PointHashGrid& grid, const std::vector<double>& xyz,
                          const std::vector<double>& queries, double radius) {
  std::size_t total = 0;
  // One cache over the whole run of queries, as the encoder keeps one over
  // a range of points: the answers are those without it.
  PointHashGrid::QueryCache cache;
  for (std::size_t k = 0; k + 2 < queries.size(); k += 3) {
    const double* q = &queries[k];
    const std::vector<std::uint32_t> expected = brute_within(xyz, q, radius);
    REQUIRE(grid.any_within(q, radius, cache) == !expected.empty());
    const std::optional<sspc::engine::Neighbour> one = grid.nearest_one(q, radius, cache);
    REQUIRE(one.has_value() == !expected.empty());
    if (one) REQUIRE(one->index == brute_nearest(xyz, q, radius, 1)[0]);
    // A query next to it mostly shares its cell, and the cache's cells.
    const double next[3] = {q[0] + 0.01 * radius, q[1] - 0.02 * radius, q[2] + 0.015 * radius};
    const std::vector<std::uint32_t> near_next = brute_nearest(xyz, next, radius, 1);
    const std::optional<sspc::engine::Neighbour> one_next = grid.nearest_one(next, radius, cache);
    REQUIRE(one_next.has_value() == !near_next.empty());
    if (one_next) REQUIRE(one_next->index == near_next[0]);
    REQUIRE(grid.any_within(next, radius, cache) == !near_next.empty());
    REQUIRE(grid_within(grid, q, radius) == expected);
    // gather_within appends, in for_each_within's order.
    std::vector<std::uint32_t> visited{7}, gathered{7};
    grid.for_each_within(q, radius, [&](std::uint32_t i) { visited.push_back(i); });
    grid.gather_within(q, radius, gathered);
    REQUIRE(gathered == visited);
    std::vector<std::uint32_t> in_order{3, 1}, scratch;
    grid.gather_within_in_order(q, radius, in_order, scratch);
    REQUIRE(in_order == expected);  // brute force's, in index order
    REQUIRE(grid.any_within(q, radius) == !expected.empty());
    for (std::size_t count : {0, 1, 6, 40}) check_nearest(grid, xyz, q, radius, count);
    total += expected.size();
  }
  return total;
}

// Two grids over the same points answer every query at xyz's points (every
// `stride`-th one) alike: the nearest in the same order of equals, and the
// points within a radius visited in the same cell order.
void require_same_answers(const PointHashGrid& a, const PointHashGrid& b, const std::vector<double>& xyz,
                          std::size_t stride, std::size_t k) {
  REQUIRE(a.size() == b.size());
  std::vector<sspc::engine::Neighbour> found_a, found_b;
  for (std::size_t i = 0; i < xyz.size() / 3; i += stride) {
    const double* q = &xyz[3 * i];
    REQUIRE(a.nearest_within(q, 0.02, k, found_a) == b.nearest_within(q, 0.02, k, found_b));
    REQUIRE(found_a.size() == found_b.size());
    for (std::size_t j = 0; j < found_a.size(); ++j) {
      REQUIRE(found_a[j].index == found_b[j].index);
      REQUIRE(found_a[j].squared_distance == found_b[j].squared_distance);
    }
    std::vector<std::uint32_t> visited_a, visited_b;
    a.for_each_within(q, 0.015, [&](std::uint32_t j) { visited_a.push_back(j); });
    b.for_each_within(q, 0.015, [&](std::uint32_t j) { visited_b.push_back(j); });
    REQUIRE(visited_a == visited_b);
  }
}

}  // namespace

TEST_CASE("hash grid queries match brute force, duplicates included", "[geometry][hash_grid]") {
  CloudRng rng(21);
  std::vector<double> xyz = sspc::test::uniform_box(2000, 1.0, rng);
  for (int k = 0; k < 300; ++k) {
    const std::size_t i = rng.below(2000);
    xyz.insert(xyz.end(), {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
  }
  std::vector<double> queries;
  for (std::size_t i = 0; i < xyz.size() / 3; i += 5) queries.insert(queries.end(), &xyz[3 * i], &xyz[3 * i] + 3);
  for (int k = 0; k < 300; ++k)
    for (int a = 0; a < 3; ++a) queries.push_back(rng.uniform(-0.2, 1.2));
  for (double cell : {0.02, 0.07}) {
    const PointHashGrid grid(xyz, cell);
    REQUIRE(grid.size() == 2300);
    std::size_t found = 0;
    for (double radius : {0.0, cell / 3, cell}) found += check_queries(grid, xyz, queries, radius);
    CHECK(found > 1000);  // not all trivially empty
  }
}

TEST_CASE("a hash grid built in pieces on threads answers as one built in a single pass",
          "[geometry][hash_grid]") {
  // 70,000 points are several build pieces; the nearest points come back
  // in the grid's own order of equals, which the pieces must not change.
  CloudRng rng(23);
  std::vector<double> xyz = sspc::test::uniform_box(70000, 1.0, rng);
  for (int k = 0; k < 5000; ++k) {
    const std::size_t i = rng.below(70000);
    xyz.insert(xyz.end(), {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
  }
  std::size_t runs = 0;
  const PointHashGrid serial(xyz, 0.01);
  const PointHashGrid parallel(xyz, 0.01, sspc::test::backwards_on_threads(runs));
  CHECK(runs > 0);
  require_same_answers(parallel, serial, xyz, 37, 8);
}

TEST_CASE("a hash grid over parts numbers their points part after part", "[geometry][hash_grid]") {
  CloudRng rng(24);
  const std::vector<double> xyz = sspc::test::uniform_box(40000, 1.0, rng);
  // Uneven parts, one empty, one past a build piece.
  const std::span<const double> all(xyz);
  const std::vector<std::span<const double>> parts = {all.subspan(0, 3 * 100), all.subspan(300, 0),
                                                      all.subspan(300, 3 * 20000), all.subspan(3 * 20100)};
  std::size_t runs = 0;
  const PointHashGrid whole(xyz, 0.01);
  const PointHashGrid in_parts(parts, 0.01, sspc::test::backwards_on_threads(runs));
  CHECK(runs > 0);
  require_same_answers(in_parts, whole, xyz, 29, 5);
}

TEST_CASE("a hash grid copies its points out in its own numbering", "[geometry][hash_grid]") {
  // A grid over parts holds its points in cell order only; the copy must
  // put each back where the parts numbered it, as a grid over one span does.
  CloudRng rng(26);
  const std::vector<double> xyz = sspc::test::uniform_box(30000, 1.0, rng);
  const std::span<const double> all(xyz);
  const std::vector<std::span<const double>> parts = {all.subspan(0, 3 * 17), all.subspan(3 * 17)};
  const PointHashGrid in_parts(parts, 0.02);
  const PointHashGrid whole(xyz, 0.02);
  CHECK(in_parts.points().empty());
  for (const PointHashGrid* grid : {&in_parts, &whole}) {
    std::vector<double> copy(xyz.size(), -1.0);
    grid->copy_points(copy);
    CHECK(copy == xyz);
  }
  std::vector<double> short_copy(xyz.size() - 3);
  CHECK_THROWS_AS(in_parts.copy_points(short_copy), sspc::Error);
}

TEST_CASE("a hash grid over parts keeps its own copy of them", "[geometry][hash_grid]") {
  // The encoder frees the sampled surface's parts once their grid is built:
  // overwriting them afterwards must change no answer, even for one part.
  CloudRng rng(25);
  const std::vector<double> xyz = sspc::test::uniform_box(5000, 1.0, rng);
  for (const std::size_t cut : {std::size_t{0}, std::size_t{2500}}) {
    std::vector<double> scratch = xyz;
    const std::span<const double> all(scratch);
    std::vector<std::span<const double>> parts = {all};
    if (cut > 0) parts = {all.subspan(0, 3 * cut), all.subspan(3 * cut)};
    const PointHashGrid grid(parts, 0.05);
    std::fill(scratch.begin(), scratch.end(), std::numeric_limits<double>::quiet_NaN());
    std::vector<double> queries;
    for (std::size_t i = 0; i < xyz.size() / 3; i += 50) queries.insert(queries.end(), &xyz[3 * i], &xyz[3 * i] + 3);
    CHECK(check_queries(grid, xyz, queries, 0.05) > 100);
  }
}

TEST_CASE("points exactly one radius away are found across cell borders", "[geometry][hash_grid]") {
  // A lattice of step h with cells of h: every neighbour sits exactly on the
  // radius, and on a cell border.
  const double h = 0.1;
  std::vector<double> xyz;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) xyz.insert(xyz.end(), {i * h, j * h, k * h});
  const PointHashGrid grid(xyz, h);
  const std::size_t found = check_queries(grid, xyz, xyz, h);
  CHECK(found > 216);  // neighbours at exactly h were found, not only the points themselves
}

TEST_CASE("an empty hash grid finds nothing and a NaN query finds nothing", "[geometry][hash_grid]") {
  const std::vector<double> none;
  const PointHashGrid empty(none, 1.0);
  const double q[3] = {0, 0, 0};
  std::vector<sspc::engine::Neighbour> found(3);
  CHECK_FALSE(empty.any_within(q, 1.0));
  CHECK(empty.nearest_within(q, 1.0, 4, found) == 0);
  CHECK(found.empty());
  const std::vector<double> one = {0, 0, 0};
  const PointHashGrid grid(one, 1.0);
  const double nan[3] = {std::numeric_limits<double>::quiet_NaN(), 0, 0};
  CHECK(grid.any_within(q, 0.0));
  CHECK(grid.nearest_within(q, 0.0, 4, found) == 1);
  CHECK(found.size() == 1);
  CHECK_FALSE(grid.any_within(nan, 1.0));
  CHECK(grid.nearest_within(nan, 1.0, 4, found) == 0);
  CHECK(grid_within(grid, nan, 1.0).empty());
  CHECK_FALSE(grid.any_within(q, std::numeric_limits<double>::quiet_NaN()));
  CHECK(grid.nearest_within(q, 1.0, 0, found) == 1);
  CHECK(found.empty());
}

TEST_CASE("queries wider than the cells read as many cells as they need", "[geometry][hash_grid]") {
  CloudRng rng(23);
  std::vector<double> xyz = sspc::test::uniform_box(1500, 1.0, rng);
  const PointHashGrid grid(xyz, 0.01);
  std::vector<double> queries(xyz.begin(), xyz.begin() + 60);
  for (int k = 0; k < 20; ++k)
    for (int a = 0; a < 3; ++a) queries.push_back(rng.uniform(-3, 4));
  std::size_t found = 0;
  for (double radius : {0.05, 0.3, 2.5}) found += check_queries(grid, xyz, queries, radius);
  CHECK(found > 1500);
  // Past the whole cloud: every point, by distance.
  const double q[3] = {0.5, 0.5, 0.5};
  CHECK(grid_within(grid, q, std::numeric_limits<double>::infinity()).size() == 1500);
  check_nearest(grid, xyz, q, std::numeric_limits<double>::infinity(), 40);
}

TEST_CASE("a cloud far from the origin answers exactly", "[geometry][hash_grid]") {
  // Coordinates of a few million with millimetre spacing: cells of 2 mm
  // keep their keys and borders where the sums put them.
  CloudRng rng(24);
  std::vector<double> xyz;
  for (int k = 0; k < 2000; ++k)
    xyz.insert(xyz.end(), {4.2e6 + rng.uniform(0, 0.2), -3.1e6 + rng.uniform(0, 0.2), 512.0 + rng.uniform(0, 0.01)});
  for (int k = 0; k < 100; ++k) xyz.insert(xyz.end(), {xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]});
  const PointHashGrid grid(xyz, 0.001);
  std::vector<double> queries(xyz.begin(), xyz.begin() + 600);
  for (std::size_t k = 0; k < 300; k += 3) queries.insert(queries.end(), {xyz[k] + 0.002, xyz[k + 1], xyz[k + 2]});
  CHECK(check_queries(grid, xyz, queries, 0.004) > 300);
  CHECK(check_queries(grid, xyz, queries, 0.001) >= 200);
}

TEST_CASE("a cloud wider than the key's cells still answers exactly", "[geometry][hash_grid]") {
  // 2^21 cells of 1e-6 span 2.1 units; this cloud spans 100.
  CloudRng rng(22);
  std::vector<double> xyz = sspc::test::uniform_box(3000, 100.0, rng);
  const PointHashGrid grid(xyz, 1e-6);
  std::vector<double> queries(xyz.begin(), xyz.begin() + 300);
  for (int k = 0; k < 100; ++k)
    for (int a = 0; a < 3; ++a) queries.push_back(rng.uniform(0, 100));
  std::vector<double> shifted(xyz.begin(), xyz.begin() + 300);
  for (std::size_t k = 0; k < shifted.size(); k += 3) shifted[k] += 0.7e-6;
  queries.insert(queries.end(), shifted.begin(), shifted.end());
  CHECK(check_queries(grid, xyz, queries, 1e-6) >= 200);  // itself, and the shifted ones their originals
}

TEST_CASE("a hash grid refuses a radius that is not positive and finite", "[geometry][hash_grid]") {
  const std::vector<double> one = {0, 0, 0};
  CHECK_THROWS_AS(PointHashGrid(one, 0.0), sspc::Error);
  CHECK_THROWS_AS(PointHashGrid(one, std::numeric_limits<double>::infinity()), sspc::Error);
  CHECK_THROWS_AS(PointHashGrid(one, std::numeric_limits<double>::quiet_NaN()), sspc::Error);
}
