// estimate_spacing on clouds whose spacing, density and noise are known.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/nearest_points.hpp"
#include "engine/geometry/point_hash_grid.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "tests/backwards_runner.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {
using sspc::engine::estimate_spacing;
using sspc::engine::PointKdTree;
using sspc::engine::SpacingEstimate;
using sspc::test::CloudRng;
}  // namespace

TEST_CASE("a regular grid has its step as spacing and 1/step^2 as density",
          "[geometry][spacing]") {
  const double step = 0.01;
  const std::vector<double> xyz = sspc::test::grid_plane(120, 100, step);
  const PointKdTree tree(xyz);
  const SpacingEstimate e = estimate_spacing(tree);
  CHECK(e.median_nn_distance == Approx(step).epsilon(1e-9));
  const double density = 1.0 / (step * step);
  CHECK(e.surface_density == Approx(density).epsilon(0.15));
  CHECK(e.plane_fit_residual < 1e-12);
  // radius_holding inverts the density: pi r^2 * density points.
  const double r = e.radius_holding(256);
  CHECK(std::numbers::pi * r * r * e.surface_density == Approx(256).epsilon(1e-12));
  CHECK(r == Approx(std::sqrt(256 / std::numbers::pi) * step).epsilon(0.08));
}

TEST_CASE("spacing of a grid does not depend on where the grid lies", "[geometry][spacing]") {
  const double step = 0.5;
  std::vector<double> xyz = sspc::test::grid_plane(80, 80, step);
  const SpacingEstimate flat = estimate_spacing(PointKdTree(xyz));
  // The same grid in the tilted plane through (100, -50, 7).
  const sspc::test::Basis b = sspc::test::basis_around({1, 2, 3});
  std::vector<double> moved;
  for (std::size_t i = 0; i < xyz.size(); i += 3)
    sspc::test::push_point(moved, Eigen::Vector3d(100, -50, 7) + xyz[i] * b.t1 + xyz[i + 1] * b.t2);
  const SpacingEstimate tilted = estimate_spacing(PointKdTree(moved));
  CHECK(tilted.median_nn_distance == Approx(flat.median_nn_distance).epsilon(1e-9));
  CHECK(tilted.surface_density == Approx(flat.surface_density).epsilon(1e-6));
  CHECK(tilted.plane_fit_residual < 1e-9);
}

TEST_CASE("exact duplicates do not make the spacing zero", "[geometry][spacing]") {
  const double step = 0.02;
  std::vector<double> xyz = sspc::test::grid_plane(60, 60, step);
  const std::vector<double> copy = xyz;
  xyz.insert(xyz.end(), copy.begin(), copy.end());
  const SpacingEstimate e = estimate_spacing(PointKdTree(xyz));
  CHECK(e.median_nn_distance == Approx(step).epsilon(1e-9));
}

TEST_CASE("the plane fit residual of a noisy plane is its noise", "[geometry][spacing]") {
  CloudRng rng(31);
  const double sigma = 0.002;
  // 40000 points on a disc of radius 1: spacing ~0.009, so 16 neighbours
  // span ~0.04, far below any curvature, and sigma is a fifth of the spacing.
  const std::vector<double> xyz =
      sspc::test::noisy_disc(40000, {3, 4, 5}, {-1, 0.5, 2}, 1.0, sigma, rng);
  const SpacingEstimate e = estimate_spacing(PointKdTree(xyz));
  CHECK(e.plane_fit_residual == Approx(sigma).epsilon(0.2));
  // Uniform random points: density n / (pi r^2) within the estimate's bias.
  CHECK(e.surface_density == Approx(40000 / std::numbers::pi).epsilon(0.25));
}

TEST_CASE("fewer than two points give an empty estimate", "[geometry][spacing]") {
  const std::vector<double> one{1, 2, 3};
  const SpacingEstimate e = estimate_spacing(PointKdTree(one));
  CHECK(e.median_nn_distance == 0);
  CHECK(e.surface_density == 0);
  CHECK(e.radius_holding(256) == 0);
  const std::vector<double> none;
  CHECK(estimate_spacing(PointKdTree(none)).surface_density == 0);
}

TEST_CASE("identical points give no spacing and no density", "[geometry][spacing]") {
  std::vector<double> xyz;
  for (int i = 0; i < 100; ++i) xyz.insert(xyz.end(), {1.5, 1.5, 1.5});
  const SpacingEstimate e = estimate_spacing(PointKdTree(xyz));
  CHECK(e.median_nn_distance == 0);
  CHECK(e.surface_density == 0);
  CHECK(e.radius_holding(256) == 0);
}

TEST_CASE("spacing samples from a grid's nearest points are the tree's", "[geometry][spacing]") {
  // A noisy relief with doubled points: no two neighbours at one distance
  // but the doubles, whose order cannot change a sum.
  CloudRng rng(41);
  std::vector<double> xyz;
  for (int k = 0; k < 40000; ++k) {
    const double x = rng.uniform(), y = rng.uniform();
    xyz.insert(xyz.end(), {x, y, 0.1 * std::sin(6 * x) + 0.002 * rng.normal()});
  }
  for (int k = 0; k < 4000; ++k) xyz.insert(xyz.end(), {xyz[9 * k], xyz[9 * k + 1], xyz[9 * k + 2]});
  const sspc::engine::PointHashGrid grid(xyz, 0.01);
  sspc::engine::NearestPoints nearest(xyz, grid);
  const sspc::engine::NearestSearch search = [&](const double* q, std::size_t k, std::uint32_t* i, double* d) {
    return nearest.search(q, k, i, d);
  };
  // Few enough samples that the grid answers them all, though it is asked
  // again wider wherever a double is among the nearest.
  const sspc::engine::SpacingSamples from_grid = sspc::engine::sample_spacing(xyz, search, 200, 30000);
  const sspc::engine::SpacingSamples from_tree = sspc::engine::sample_spacing(PointKdTree(xyz), 200, 30000);
  CHECK_FALSE(nearest.built_tree());
  CHECK(from_grid.nn_distance == from_tree.nn_distance);
  CHECK(from_grid.density == from_tree.density);
  CHECK(from_grid.residual == from_tree.residual);
  CHECK(from_grid.residual_area == from_tree.residual_area);
  CHECK(from_grid.residual.size() == 200);
}

TEST_CASE("spacing samples measured in pieces on threads are those of one pass", "[geometry][spacing]") {
  // A relief whose samples the grid answers until a piece's have cost what
  // a tree would, the shared tree the rest; then
  // the same with a sparse line of points fifty cells apart, which only
  // the tree answers.
  CloudRng rng(43);
  std::vector<double> xyz;
  for (int k = 0; k < 30000; ++k) {
    const double x = rng.uniform(), y = rng.uniform();
    xyz.insert(xyz.end(), {x, y, 0.1 * std::sin(6 * x) + 0.002 * rng.normal()});
  }
  for (const bool far_line : {false, true}) {
    if (far_line)
      for (int k = 0; k < 400; ++k) xyz.insert(xyz.end(), {2.0 + k, 0.5, 0.0});
    const sspc::engine::PointHashGrid grid(xyz, 0.01);
    std::size_t runs = 0;
    const std::size_t n = xyz.size() / 3;
    const sspc::engine::SpacingSamples serial = sspc::engine::sample_spacing(xyz, grid, 2000, n, {});
    const sspc::engine::SpacingSamples parallel =
        sspc::engine::sample_spacing(xyz, grid, 2000, n, sspc::test::backwards_on_threads(runs));
    const sspc::engine::SpacingSamples tree = sspc::engine::sample_spacing(PointKdTree(xyz), 2000, n);
    CHECK(runs == 1);
    CHECK(parallel.nn_distance == serial.nn_distance);
    CHECK(parallel.density == serial.density);
    CHECK(parallel.residual == serial.residual);
    CHECK(parallel.residual_area == serial.residual_area);
    CHECK(parallel.residual.size() == 2000);
    // Every sample's distances are exact, whichever search answered it.
    CHECK(parallel.nn_distance == tree.nn_distance);
  }
}
