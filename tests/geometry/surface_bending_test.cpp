// bending_quantile on surfaces whose bending at a radius is known: a plane
// (none once the noise is taken out), a sphere (about 0.144 r / rho), two
// parallel sheets (half their gap over the radius), and a plane beside a
// sphere, whose quantiles tell them apart.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/geometry/point_hash_grid.hpp"
#include "engine/geometry/surface_bending.hpp"
#include "tests/backwards_runner.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {
using sspc::engine::bending_quantile;
using sspc::engine::PointHashGrid;
using sspc::test::CloudRng;

constexpr std::size_t kSamples = 256;

double bending(const std::vector<double>& xyz, double radius, double noise = 0) {
  const PointHashGrid grid(xyz, radius);
  return bending_quantile(xyz, grid, radius, noise, 0.5, kSamples, xyz.size() / 3);
}

// n points uniform in area on the sphere of radius rho about the origin.
std::vector<double> sphere(std::size_t n, double rho, CloudRng& rng) {
  std::vector<double> xyz;
  for (std::size_t i = 0; i < n; ++i) {
    const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * std::numbers::pi);
    const double s = std::sqrt(1 - z * z);
    xyz.insert(xyz.end(), {rho * s * std::cos(phi), rho * s * std::sin(phi), rho * z});
  }
  return xyz;
}
}  // namespace

TEST_CASE("a plane does not bend, with its noise taken out", "[geometry][bending]") {
  CloudRng rng(11);
  const double sigma = 0.01;
  const std::vector<double> xyz = sspc::test::noisy_disc(20000, {0, 0, 0}, {0.3, -0.2, 1}, 10, sigma, rng);
  CHECK(bending(sspc::test::grid_plane(100, 100, 0.1), 0.8) < 1e-9);
  // Left in, the noise reads as sigma / r.
  CHECK(bending(xyz, 0.8) == Approx(sigma / 0.8).epsilon(0.15));
  CHECK(bending(xyz, 0.8, sigma) < 0.2 * sigma / 0.8);
}

TEST_CASE("a sphere bends by about 0.144 r / rho", "[geometry][bending]") {
  CloudRng rng(12);
  const double rho = 3;
  const std::vector<double> xyz = sphere(200000, rho, rng);
  for (const double r : {0.5, 1.0}) {
    INFO("r " << r);
    CHECK(bending(xyz, r) == Approx(r / (2 * std::sqrt(12.0) * rho)).epsilon(0.1));
  }
  // Wider discs bend more: the rule that grows a tile's radius sees it.
  CHECK(bending(xyz, 1.0) > 1.8 * bending(xyz, 0.5));
}

TEST_CASE("two sheets in one disc read as half their gap over the radius", "[geometry][bending]") {
  CloudRng rng(13);
  std::vector<double> xyz = sspc::test::noisy_disc(20000, {0, 0, 0}, {0, 0, 1}, 10, 0, rng);
  const std::vector<double> upper = sspc::test::noisy_disc(20000, {0, 0, 0.4}, {0, 0, 1}, 10, 0, rng);
  xyz.insert(xyz.end(), upper.begin(), upper.end());
  CHECK(bending(xyz, 1.0) == Approx(0.2).epsilon(0.05));
}

TEST_CASE("bending is 0 without points to fit and the same however it is run", "[geometry][bending]") {
  const std::vector<double> none;
  const PointHashGrid empty(none, 1.0);
  CHECK(bending_quantile(none, empty, 1.0, 0, 0.5, kSamples, 0) == 0);
  // Points too far apart for any disc to hold a plane's worth of them.
  const std::vector<double> sparse = sspc::test::grid_plane(10, 10, 5.0);
  CHECK(bending(sparse, 1.0) == 0);

  CloudRng rng(14);
  const std::vector<double> xyz = sphere(50000, 2, rng);
  const PointHashGrid grid(xyz, 0.6);
  const double in_order = bending_quantile(xyz, grid, 0.6, 0, 0.75, 1000, xyz.size() / 3);
  std::size_t runs = 0;
  const double backwards =
      bending_quantile(xyz, grid, 0.6, 0, 0.75, 1000, xyz.size() / 3, sspc::test::backwards_on_threads(runs));
  CHECK(runs == 1);  // in pieces
  CHECK(in_order == backwards);
  CHECK(in_order > 0);
}

TEST_CASE("the quantiles of a plane beside a sphere are the plane's below, the sphere's above",
          "[geometry][bending]") {
  CloudRng rng(15);
  const double rho = 3, r = 1.0;
  // A disc and a sphere of about the same point count and density, far
  // apart: a quarter of the samples on each side of the middle is theirs.
  std::vector<double> xyz = sspc::test::noisy_disc(60000, {0, 0, 0}, {0, 0, 1}, 2 * rho, 0, rng);
  std::vector<double> ball = sphere(60000, rho, rng);
  for (std::size_t i = 0; i < ball.size(); i += 3) ball[i] += 100;
  xyz.insert(xyz.end(), ball.begin(), ball.end());
  const PointHashGrid grid(xyz, r);
  const auto q = [&](double quantile) {
    return bending_quantile(xyz, grid, r, 0, quantile, 2000, xyz.size() / 3);
  };
  const double sphere_bending = r / (2 * std::sqrt(12.0) * rho);
  CHECK(q(0.25) < 0.1 * sphere_bending);
  CHECK(q(0.75) == Approx(sphere_bending).epsilon(0.1));
  CHECK(q(0) <= q(0.25));
  CHECK(q(0.75) <= q(1));
  // Quantiles outside 0..1 are the extremes.
  CHECK(q(-1) == q(0));
  CHECK(q(2) == q(1));
}
