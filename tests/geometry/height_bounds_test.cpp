// HeightBounds: the rough polar angle stays within its stated error of the
// sampler's angle, and every height RadialGrid::interpolate_polar gives lies
// within the band's bounds and within the bounds near its angle: at random
// points, next to every bin edge and ring, for rough and smooth heights.
#include <catch2/catch.hpp>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "engine/geometry/height_bounds.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {

using sspc::engine::HeightBounds;
using sspc::engine::RadialGrid;
using sspc::test::CloudRng;

// The surface sampler's angle: atan2 moved into [0, 2 pi).
double polar_angle(double u, double v) {
  const double phi = std::atan2(v, u);
  return phi < 0 ? phi + 2 * std::numbers::pi : phi;
}

// Angular distance, the two ends of [0, 2 pi] being one angle.
double angle_gap(double a, double b) {
  const double d = std::abs(a - b);
  return std::min(d, 2 * std::numbers::pi - d);
}

// Points at random, then next to every bin edge (by a few ulps and by
// a little more than the rough angle's error) and at every ring's radius.
std::vector<std::array<double, 2>> probe_points(const RadialGrid& g, CloudRng& rng) {
  std::vector<std::array<double, 2>> points;
  const double r = g.radius();
  for (int k = 0; k < 4000; ++k) points.push_back({rng.uniform(-r, r), rng.uniform(-r, r)});
  for (int j = 0; j < g.bins(); ++j)
    for (double off : {-3e-3, -1e-9, -1e-15, 0.0, 1e-15, 1e-9, 3e-3})
      for (int i = 0; i < g.bins(); ++i)
        for (double scale : {1 - 1e-7, 1.0, 1 + 1e-7}) {
          const double rho = g.ring_radius(i) * scale;
          const double phi = g.angle(j) + off;
          points.push_back({rho * std::cos(phi), rho * std::sin(phi)});
        }
  return points;
}

void check_bounds_hold(const RadialGrid& g, const std::vector<float>& heights, CloudRng& rng) {
  const HeightBounds bounds(g);
  std::vector<HeightBounds::Range> bands(static_cast<std::size_t>(g.band_count()));
  bounds.bands(heights, bands);
  std::size_t checked = 0;
  const std::vector<std::array<double, 2>> points = probe_points(g, rng);
  for (const auto& [u, v] : points) {
    const double rho = std::sqrt(u * u + v * v), phi = polar_angle(u, v);
    const double h = g.interpolate_polar(heights, rho, phi);
    const int band = g.band_of(rho);
    if (band < 0) continue;  // on a ring's edge: no band is claimed there
    REQUIRE(band < g.band_count());
    ++checked;
    const double slack = 1e-12;
    INFO("bins " << g.bins() << " u " << u << " v " << v << " band " << band);
    REQUIRE(h >= bands[band].lo - slack);
    REQUIRE(h <= bands[band].hi + slack);
    if (band == 0) continue;
    const HeightBounds::Range near = bounds.near(heights, band, u, v);
    REQUIRE(h >= near.lo - slack);
    REQUIRE(h <= near.hi + slack);
    // Near the angle the bounds are no wider than over every angle.
    REQUIRE(near.lo >= bands[band].lo - slack);
    REQUIRE(near.hi <= bands[band].hi + slack);
  }
  // Only the points put on a ring's radius exactly lack a band.
  CHECK(checked + static_cast<std::size_t>(g.bins() * g.bins() * 7) >= points.size());
}

}  // namespace

TEST_CASE("the rough angle lies within its error of atan2's", "[geometry][height_bounds]") {
  CloudRng rng(7);
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const double u = rng.uniform(-1, 1), v = rng.uniform(-1, 1);
    worst = std::max(worst, angle_gap(HeightBounds::rough_angle(u, v), polar_angle(u, v)));
  }
  // On and next to the axes and diagonals, signed zeros included.
  for (double u : {1.0, -1.0, 0.0, -0.0, 1e-300, -1e-300})
    for (double v : {1.0, -1.0, 0.0, -0.0, 1e-300, -1e-300, 1.0 + 1e-15, -1.0 + 1e-15}) {
      if (u == 0 && v == 0) continue;
      worst = std::max(worst, angle_gap(HeightBounds::rough_angle(u, v), polar_angle(u, v)));
    }
  CHECK(worst < 7e-4);
  CHECK(worst < HeightBounds::kAngleError);
  for (double u : {1.0, -1.0, 0.5})
    for (double v : {0.3, -0.3, 1.0, -1.0}) {
      const double phi = HeightBounds::rough_angle(u, v);
      CHECK(phi >= 0);
      CHECK(phi <= 2 * std::numbers::pi);
    }
}

TEST_CASE("band_of tells the rings the stencil reads, or that rho is at an edge", "[geometry][height_bounds]") {
  for (int bins : {4, 7, 16}) {
    const RadialGrid g(bins, 0.8);
    int edges = 0;
    for (int k = 0; k <= 4000; ++k) {
      const double rho = g.radius() * k / 4000.0;
      const RadialGrid::Stencil s = g.stencil(rho, 1.0);
      const int band = g.band_of(rho);
      if (band < 0) {
        // Within a hair of an edge: rho * bins / R - 0.5 is an integer there.
        const double x = rho * bins / g.radius() - 0.5;
        REQUIRE(std::abs(x - std::round(x)) < 1e-8);
        ++edges;
        continue;
      }
      switch (s.kind) {
        case RadialGrid::Stencil::Kind::Centre: REQUIRE(band == 0); break;
        case RadialGrid::Stencil::Kind::Outer: REQUIRE(band == bins); break;
        case RadialGrid::Stencil::Kind::Rings:
          // rings[1] is the stencil's first ring i0 (the others clamp round it).
          REQUIRE(band == s.rings[1] + 1);
          break;
      }
    }
    // Only the steps that land on an edge: one per 4000 / (2 bins) steps at most.
    CHECK(edges <= 2 * bins + 1);
    // Between the edges every rho has its band.
    for (int i = 0; i + 1 < bins; ++i) CHECK(g.band_of((i + 1.0) * g.radius() / bins) == i + 1);
    CHECK(g.band_of(0) == 0);
    CHECK(g.band_of(g.radius()) == bins);
    CHECK(g.band_of(std::numeric_limits<double>::quiet_NaN()) == -1);
  }
}

TEST_CASE("interpolated heights lie within their bounds", "[geometry][height_bounds]") {
  CloudRng rng(11);
  for (int bins : {4, 7, 16, 32}) {
    const RadialGrid g(bins, 0.5);
    std::vector<float> rough(static_cast<std::size_t>(g.samples()));
    for (float& h : rough) h = static_cast<float>(rng.uniform(-1, 1));
    check_bounds_hold(g, rough, rng);
    // One spike over a tilted plane: the cubic overshoots next to it.
    std::vector<float> spike(rough.size());
    for (int i = 0; i < bins; ++i)
      for (int j = 0; j < bins; ++j)
        spike[i * bins + j] = static_cast<float>(0.1 * g.sample_u(i * bins + j) - 0.05 * g.sample_v(i * bins + j));
    spike[static_cast<std::size_t>(bins / 2) * bins + 1] = 3.0f;
    check_bounds_hold(g, spike, rng);
  }
}

TEST_CASE("constant heights are bounded exactly, and a height that is not finite bounds nothing",
          "[geometry][height_bounds]") {
  const RadialGrid g(16, 1.0);
  const HeightBounds bounds(g);
  std::vector<float> flat(static_cast<std::size_t>(g.samples()), 0.25f);
  std::vector<HeightBounds::Range> bands(static_cast<std::size_t>(g.band_count()));
  bounds.bands(flat, bands);
  for (const HeightBounds::Range& r : bands) {
    CHECK(r.lo == 0.25);
    CHECK(r.hi == 0.25);
  }
  const HeightBounds::Range near = bounds.near(flat, 5, 0.3, -0.1);
  CHECK(near.lo == 0.25);
  CHECK(near.hi == 0.25);

  flat[5 * 16 + 3] = std::numeric_limits<float>::quiet_NaN();
  bounds.bands(flat, bands);
  // Ring 5 is read by the bands of intervals 3 .. 6 (bands 4 .. 7).
  for (int band = 0; band < g.band_count(); ++band) {
    const bool reads_ring_5 = band >= 4 && band <= 7;
    INFO("band " << band);
    CHECK(std::isfinite(bands[band].hi - bands[band].lo) == !reads_ring_5);
  }
}
