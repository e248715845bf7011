// SeedSelector (paper §4.1) against brute-force neighbour counts: the cover
// property for every point with enough neighbours, seeds pairwise more than
// R apart, no seed among sparse points, outliers left uncovered.
#include <catch2/catch.hpp>
#include <cstdint>
#include <set>
#include <vector>

#include "engine/geometry/canonical_order.hpp"
#include "engine/geometry/point_hash_grid.hpp"
#include "engine/geometry/seed_selector.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {

using sspc::engine::PointHashGrid;
using sspc::engine::SeedSelection;
using sspc::engine::SeedSelector;
using sspc::test::CloudRng;

double dist_sq(const std::vector<double>& xyz, std::size_t a, std::size_t b) {
  return (sspc::test::point_at(xyz, a) - sspc::test::point_at(xyz, b)).squaredNorm();
}

std::vector<std::size_t> brute_counts(const std::vector<double>& xyz, double radius) {
  const std::size_t n = xyz.size() / 3;
  std::vector<std::size_t> count(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) count[i] += dist_sq(xyz, i, j) <= radius * radius;
  return count;
}

struct Scene {
  std::vector<double> xyz;
  std::vector<std::size_t> outliers;  // isolated points, far from everything
};

// A noisy plane, a sparse scatter near it, and isolated outliers.
Scene make_scene() {
  CloudRng rng(21);
  Scene s;
  s.xyz = sspc::test::noisy_disc(2500, {0, 0, 0}, {0.2, -0.1, 1}, 1.0, 0.005, rng);
  for (int k = 0; k < 40; ++k)  // sparse: a few points per R-ball
    sspc::test::push_point(s.xyz, {rng.uniform(2, 4), rng.uniform(-1, 1), 0.3});
  for (int k = 0; k < 5; ++k) {
    s.outliers.push_back(s.xyz.size() / 3);
    sspc::test::push_point(s.xyz, {10.0 + 3 * k, -7.0, 5.0 - k});
  }
  return s;
}

// Any cell answers the same; this one is near the selection radii.
constexpr double kGridRadius = 0.1;

}  // namespace

TEST_CASE("seed selection covers every well-sampled point", "[geometry][seeds]") {
  const Scene scene = make_scene();
  const double radius = 0.15;
  const int min_neighbors = 12;
  const PointHashGrid grid(scene.xyz, kGridRadius);
  const SeedSelection sel = SeedSelector(radius, min_neighbors).select(scene.xyz, grid);
  const std::size_t n = grid.size();
  REQUIRE(sel.covered.size() == n);
  REQUIRE(!sel.seeds.empty());

  const std::vector<std::size_t> count = brute_counts(scene.xyz, radius);
  std::vector<char> near_seed(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t s : sel.seeds) near_seed[i] |= dist_sq(scene.xyz, i, s) <= radius * radius;

  std::size_t eligible = 0, uncovered = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (count[i] >= static_cast<std::size_t>(min_neighbors)) {
      ++eligible;
      REQUIRE(near_seed[i]);
    }
    REQUIRE(static_cast<bool>(sel.covered[i]) == static_cast<bool>(near_seed[i]));
    uncovered += !near_seed[i];
  }
  CHECK(sel.uncovered == uncovered);
  CHECK(eligible >= 2400);
  for (std::size_t o : scene.outliers) CHECK(sel.covered[o] == 0);
  CHECK(sel.uncovered >= scene.outliers.size());
}

TEST_CASE("seeds are distinct, eligible and pairwise farther than R", "[geometry][seeds]") {
  const Scene scene = make_scene();
  const double radius = 0.15;
  const int min_neighbors = 12;
  const PointHashGrid grid(scene.xyz, kGridRadius);
  const SeedSelection sel = SeedSelector(radius, min_neighbors).select(scene.xyz, grid);
  const std::vector<std::size_t> count = brute_counts(scene.xyz, radius);
  const std::set<std::uint32_t> unique(sel.seeds.begin(), sel.seeds.end());
  CHECK(unique.size() == sel.seeds.size());
  for (std::size_t a = 0; a < sel.seeds.size(); ++a) {
    REQUIRE(count[sel.seeds[a]] >= static_cast<std::size_t>(min_neighbors));
    for (std::size_t b = a + 1; b < sel.seeds.size(); ++b)
      REQUIRE(dist_sq(scene.xyz, sel.seeds[a], sel.seeds[b]) > radius * radius);
  }
  for (std::size_t o : scene.outliers) CHECK(unique.count(static_cast<std::uint32_t>(o)) == 0);
  // A disc of radius 1 cannot hold more seeds than R/2-discs fit in it.
  CHECK(sel.seeds.size() < (1.0 + radius / 2) * (1.0 + radius / 2) / (radius * radius / 4));
}

TEST_CASE("seed selection is deterministic", "[geometry][seeds]") {
  const Scene scene = make_scene();
  const PointHashGrid grid(scene.xyz, kGridRadius);
  const SeedSelection a = SeedSelector(0.1, 8).select(scene.xyz, grid);
  const SeedSelection b = SeedSelector(0.1, 8).select(scene.xyz, grid);
  CHECK(a.seeds == b.seeds);
  CHECK(a.covered == b.covered);
}

TEST_CASE("min_neighbors of 1 covers every point, outliers included", "[geometry][seeds]") {
  const Scene scene = make_scene();
  const PointHashGrid grid(scene.xyz, kGridRadius);
  const SeedSelection sel = SeedSelector(0.15, 1).select(scene.xyz, grid);
  CHECK(sel.uncovered == 0);
  const std::set<std::uint32_t> seeds(sel.seeds.begin(), sel.seeds.end());
  for (std::size_t o : scene.outliers) CHECK(seeds.count(static_cast<std::uint32_t>(o)) == 1);
}

TEST_CASE("a cloud sparser than min_neighbors yields no seed", "[geometry][seeds]") {
  CloudRng rng(22);
  const std::vector<double> xyz = sspc::test::uniform_box(200, 10.0, rng);
  const PointHashGrid grid(xyz, kGridRadius);
  const SeedSelection sel = SeedSelector(0.2, 5).select(xyz, grid);
  CHECK(sel.seeds.empty());
  CHECK(sel.uncovered == 200);
}

TEST_CASE("an empty cloud yields an empty selection", "[geometry][seeds]") {
  const std::vector<double> none;
  const PointHashGrid grid(none, kGridRadius);
  const SeedSelection sel = SeedSelector(1.0, 1).select(none, grid);
  CHECK(sel.seeds.empty());
  CHECK(sel.covered.empty());
  CHECK(sel.uncovered == 0);
}

TEST_CASE("over the canonical order the first seeds fall in every quarter of a square", "[geometry][seeds]") {
  // A 64 x 64 lattice of spacing 1 in the order a tile codes it: the first
  // four points offered are one of each quarter, far apart, so the first
  // four seeds are one in each (a scramble would put two in one quarter
  // about nine times in ten).
  std::vector<double> lattice;
  for (int x = 0; x < 64; ++x)
    for (int y = 0; y < 64; ++y) lattice.insert(lattice.end(), {static_cast<double>(x), static_cast<double>(y), 0.0});
  const std::vector<std::uint32_t> order = sspc::engine::canonical_order(lattice, lattice.size() / 3);
  std::vector<double> xyz;
  for (std::uint32_t i : order) xyz.insert(xyz.end(), &lattice[3 * std::size_t{i}], &lattice[3 * std::size_t{i}] + 3);
  const PointHashGrid grid(xyz, 2.0);
  const SeedSelection sel = SeedSelector(4.0, 8).select(xyz, grid);
  REQUIRE(sel.seeds.size() >= 4);
  std::set<int> quarters;
  for (std::size_t k = 0; k < 4; ++k) {
    const double* p = &xyz[3 * std::size_t{sel.seeds[k]}];
    quarters.insert((p[0] >= 32 ? 1 : 0) + (p[1] >= 32 ? 2 : 0));
  }
  CHECK(quarters.size() == 4);
  CHECK(sel.uncovered == 0);
}
