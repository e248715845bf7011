// RadiusIndex against brute force, over a grid of sparse cells and over a
// k-d tree (the same points asked at a radius whose cells are crowded):
// any_within and nearest_within, the nearest of equals by index, with exact
// duplicates, points exactly one radius away, queries off the cloud, over
// parts. Which structure answers is what keeps a large --error's surface
// checks from reading every point of a crowded cell.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "engine/geometry/radius_index.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {

using sspc::engine::Neighbour;
using sspc::engine::RadiusIndex;
using sspc::test::CloudRng;

double squared_distance(const std::vector<double>& xyz, std::size_t i, const double* q) {
  const double dx = q[0] - xyz[3 * i], dy = q[1] - xyz[3 * i + 1], dz = q[2] - xyz[3 * i + 2];
  return dx * dx + dy * dy + dz * dz;
}

// The nearest within radius by brute force, of equals the first.
std::optional<Neighbour> brute_nearest(const std::vector<double>& xyz, const double* q, double radius) {
  std::optional<Neighbour> best;
  for (std::size_t i = 0; i < xyz.size() / 3; ++i) {
    const double d = squared_distance(xyz, i, q);
    if (d <= radius * radius && (!best || d < best->squared_distance))
      best = Neighbour{static_cast<std::uint32_t>(i), d};
  }
  return best;
}

// Every query answers as brute force does; returns how many found a point.
std::size_t check_queries(const RadiusIndex& index, const std::vector<double>& xyz,
                          const std::vector<double>& queries, double radius) {
  std::size_t found = 0;
  for (std::size_t k = 0; k + 2 < queries.size(); k += 3) {
    const double* q = &queries[k];
    const std::optional<Neighbour> expected = brute_nearest(xyz, q, radius);
    const std::optional<Neighbour> got = index.nearest_within(q, radius);
    REQUIRE(index.any_within(q, radius) == expected.has_value());
    REQUIRE(got.has_value() == expected.has_value());
    if (expected) {
      REQUIRE(got->index == expected->index);
      REQUIRE(got->squared_distance == expected->squared_distance);
    }
    found += expected.has_value();
  }
  return found;
}

// A plane sampled on a jittered lattice of step h, each of `copies` times
// (later copies numbered after), 0.05 off the plane at most.
std::vector<double> noisy_plane(int side, double h, int copies, CloudRng& rng) {
  std::vector<double> xyz;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      xyz.insert(xyz.end(), {h * (i + rng.uniform(-0.3, 0.3)), h * (j + rng.uniform(-0.3, 0.3)),
                             rng.uniform(-0.05, 0.05)});
  const std::size_t n = xyz.size();
  for (int c = 1; c < copies; ++c) xyz.insert(xyz.end(), xyz.begin(), xyz.begin() + static_cast<std::ptrdiff_t>(n));
  return xyz;
}

std::vector<double> queries_near(const std::vector<double>& xyz, double extent, CloudRng& rng) {
  std::vector<double> queries;
  for (std::size_t i = 0; i < xyz.size() / 3; i += 37) queries.insert(queries.end(), &xyz[3 * i], &xyz[3 * i] + 3);
  for (int k = 0; k < 200; ++k)
    queries.insert(queries.end(), {rng.uniform(-0.2, 1.2) * extent, rng.uniform(-0.2, 1.2) * extent,
                                   rng.uniform(-0.5, 0.5) * extent});
  return queries;
}

}  // namespace

TEST_CASE("a radius index over sparse cells and over crowded ones answers as brute force",
          "[geometry][radius_index]") {
  CloudRng rng(31);
  const std::vector<double> xyz = noisy_plane(60, 0.1, 2, rng);  // 7,200 points over 6 x 6
  const std::vector<double> queries = queries_near(xyz, 6.0, rng);
  // Cells of 0.1 hold a point or two (each twice); cells of 2 hold about
  // 800: the grid, then the tree.
  const RadiusIndex sparse(xyz, 0.05);
  const RadiusIndex crowded(xyz, 1.0);
  CHECK_FALSE(sparse.uses_tree());
  CHECK(crowded.uses_tree());
  for (const RadiusIndex* index : {&sparse, &crowded}) {
    std::size_t found = 0;
    for (double radius : {0.0, 0.05, 0.3, 1.0, 4.0}) found += check_queries(*index, xyz, queries, radius);
    CHECK(found > 500);  // not all trivially empty
  }
}

TEST_CASE("a crowded radius index finds points exactly one radius away, the first of equals",
          "[geometry][radius_index]") {
  // A lattice of step 0.1, twice: every neighbour sits exactly 0.1 away
  // (or at a diagonal's exact sum), and each has a copy numbered later.
  std::vector<double> xyz;
  for (int copy = 0; copy < 2; ++copy)
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j)
        for (int k = 0; k < 4; ++k) xyz.insert(xyz.end(), {i * 0.1, j * 0.1, k * 0.1});
  const RadiusIndex index(xyz, 0.5);
  REQUIRE(index.uses_tree());
  std::vector<double> queries = xyz;
  for (std::size_t k = 0; k < 300; k += 3) queries.insert(queries.end(), {xyz[k] + 0.05, xyz[k + 1] + 0.05, xyz[k + 2]});
  CHECK(check_queries(index, xyz, queries, 0.1) == queries.size() / 3);
  CHECK(check_queries(index, xyz, queries, 0.0) == xyz.size() / 3);  // the lattice points themselves
  // Halfway between four lattice points (eight with the copies): the first.
  const double centre[3] = {0.35, 0.45, 0.1};
  const std::optional<Neighbour> nearest = index.nearest_within(centre, 0.1);
  REQUIRE(nearest);
  CHECK(nearest->index == brute_nearest(xyz, centre, 0.1)->index);
  CHECK(nearest->index < xyz.size() / 6);  // of the first copy
}

TEST_CASE("a radius index over parts numbers their points part after part, on either structure",
          "[geometry][radius_index]") {
  CloudRng rng(32);
  const std::vector<double> xyz = noisy_plane(40, 0.1, 1, rng);
  const std::size_t cut = 3 * 700;
  const std::vector<double> first(xyz.begin(), xyz.begin() + cut), second(xyz.begin() + cut, xyz.end());
  const std::span<const double> parts[] = {first, second, {}};
  const std::vector<double> queries = queries_near(xyz, 4.0, rng);
  for (double radius : {0.05, 1.0}) {
    const RadiusIndex index(parts, radius);
    CHECK(index.uses_tree() == (radius > 0.5));
    REQUIRE(index.size() == xyz.size() / 3);
    CHECK(check_queries(index, xyz, queries, radius) >= 40);  // at least the queries at its points
  }
}

TEST_CASE("an empty radius index finds nothing, nor does a NaN query", "[geometry][radius_index]") {
  const std::vector<double> none;
  const RadiusIndex empty(none, 1.0);
  const double q[3] = {0, 0, 0};
  CHECK_FALSE(empty.any_within(q, 1.0));
  CHECK_FALSE(empty.nearest_within(q, 1.0));
  CloudRng rng(33);
  const std::vector<double> xyz = noisy_plane(30, 0.1, 1, rng);
  const RadiusIndex crowded(xyz, 1.0);
  REQUIRE(crowded.uses_tree());
  const double nan[3] = {std::numeric_limits<double>::quiet_NaN(), 0, 0};
  CHECK_FALSE(crowded.any_within(nan, 1.0));
  CHECK_FALSE(crowded.nearest_within(nan, 1.0));
  CHECK_FALSE(crowded.nearest_within(q, std::numeric_limits<double>::quiet_NaN()));
}
