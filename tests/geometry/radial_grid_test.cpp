// RadialGrid: the pattern of paper §4.2, its area weights, and interpolation
// that reproduces the samples, constants exactly and linear functions closely.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/geometry/radial_grid.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {

using sspc::engine::RadialGrid;
using sspc::test::CloudRng;

// Heights of f(u, v) at the grid's samples.
template <class F>
std::vector<float> sampled(const RadialGrid& g, F&& f) {
  std::vector<float> h(static_cast<std::size_t>(g.samples()));
  for (int i = 0; i < g.bins(); ++i)
    for (int j = 0; j < g.bins(); ++j) {
      const double r = g.ring_radius(i), t = g.angle(j);
      h[i * g.bins() + j] = static_cast<float>(f(r * std::cos(t), r * std::sin(t)));
    }
  return h;
}

}  // namespace

TEST_CASE("the radial pattern follows the paper", "[geometry][radial_grid]") {
  const RadialGrid g(16, 2.0);
  CHECK(g.samples() == 256);
  CHECK(g.radius() == 2.0);
  for (int i = 0; i < 16; ++i) CHECK(g.ring_radius(i) == Approx((0.5 + i) * 2.0 / 16).epsilon(1e-15));
  for (int j = 0; j < 16; ++j) CHECK(g.angle(j) == Approx(j * 2 * std::numbers::pi / 16).epsilon(1e-15));
}

TEST_CASE("sample weights have mean square 1 and follow ring areas", "[geometry][radial_grid]") {
  for (int bins : {4, 7, 16, 32, 64}) {
    const RadialGrid g(bins, 0.3);
    REQUIRE(g.weights().size() == static_cast<std::size_t>(g.samples()));
    double sum_sq = 0;
    for (double w : g.weights()) sum_sq += w * w;
    CHECK(sum_sq / g.samples() == Approx(1).epsilon(1e-12));
    const double w0 = g.weight(0);
    for (int i = 0; i < bins; ++i)
      for (int j = 0; j < bins; ++j) {
        const double w = g.weight(i * bins + j);
        // The area of ring i is proportional to its radius (1 + 2i).
        REQUIRE(w * w / (w0 * w0) == Approx(1.0 + 2 * i).epsilon(1e-12));
      }
  }
}

TEST_CASE("interpolation returns the samples at the sample positions", "[geometry][radial_grid]") {
  CloudRng rng(51);
  for (int bins : {8, 16}) {
    const RadialGrid g(bins, 1.5);
    std::vector<float> h(static_cast<std::size_t>(g.samples()));
    for (float& x : h) x = static_cast<float>(rng.uniform(-1, 1));
    for (int i = 0; i < bins; ++i)
      for (int j = 0; j < bins; ++j) {
        const double r = g.ring_radius(i), t = g.angle(j);
        const double got = g.interpolate(h, r * std::cos(t), r * std::sin(t));
        REQUIRE(got == Approx(h[i * bins + j]).margin(1e-9));
      }
  }
}

TEST_CASE("interpolation reproduces a constant exactly", "[geometry][radial_grid]") {
  CloudRng rng(52);
  const RadialGrid g(16, 1.0);
  const std::vector<float> h(256, 0.375f);
  for (int k = 0; k < 5000; ++k) {
    const double u = rng.uniform(-1.3, 1.3), v = rng.uniform(-1.3, 1.3);
    REQUIRE(g.interpolate(h, u, v) == Approx(0.375).margin(1e-12));
  }
  CHECK(g.interpolate(h, 0, 0) == Approx(0.375).margin(1e-12));
}

TEST_CASE("interpolation reproduces linear functions closely", "[geometry][radial_grid]") {
  CloudRng rng(53);
  const double radius = 2.0;
  const RadialGrid g(16, radius);
  for (int trial = 0; trial < 10; ++trial) {
    const double a = rng.uniform(-1, 1), b = rng.uniform(-1, 1), c = rng.uniform(-1, 1);
    auto f = [&](double u, double v) { return a * u + b * v + c; };
    const std::vector<float> h = sampled(g, f);
    const double slope = std::hypot(a, b);
    double worst = 0;
    for (int k = 0; k < 3000; ++k) {
      // Inside the outer ring, where the samples enclose the point.
      const Eigen::Vector2d uv = rng.in_disc(g.ring_radius(15));
      worst = std::max(worst, std::abs(g.interpolate(h, uv.x(), uv.y()) - f(uv.x(), uv.y())));
    }
    // Catmull-Rom along a ring of 16 samples follows the sinusoid
    // a r cos(theta) + b r sin(theta) to within a percent of its amplitude.
    CHECK(worst < 0.01 * slope * radius + 1e-6);
    // Along a ray from the centre the function is linear and so is the blend.
    CHECK(g.interpolate(h, 0, 0) == Approx(c).margin(1e-6));
  }
}

TEST_CASE("interpolation is periodic in angle and constant beyond the outer ring",
          "[geometry][radial_grid]") {
  CloudRng rng(54);
  const RadialGrid g(12, 1.0);
  std::vector<float> h(static_cast<std::size_t>(g.samples()));
  for (float& x : h) x = static_cast<float>(rng.uniform(-1, 1));
  for (int k = 0; k < 500; ++k) {
    const double r = rng.uniform(0.01, 0.99);
    const double eps = 1e-9;
    // Across the angle wrap at theta = 0: continuous.
    const double above = g.interpolate(h, r * std::cos(eps), r * std::sin(eps));
    const double below = g.interpolate(h, r * std::cos(-eps), r * std::sin(-eps));
    REQUIRE(above == Approx(below).margin(1e-6));
    // Beyond the outer ring the outer ring's value repeats.
    const double t = rng.uniform(0, 2 * std::numbers::pi);
    const double rim = g.interpolate(h, g.ring_radius(11) * std::cos(t), g.ring_radius(11) * std::sin(t));
    REQUIRE(g.interpolate(h, 1.7 * std::cos(t), 1.7 * std::sin(t)) == Approx(rim).margin(1e-9));
  }
}
