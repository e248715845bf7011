// HeightMapBuilder on analytic surfaces given in the patch frame: heights at
// the bins against the exact surface, noise averaged out, sheets and
// outliers rejected, and the support extents of partial patches.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/geometry/height_map_builder.hpp"
#include "engine/geometry/patch_support.hpp"
#include "engine/geometry/radial_grid.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {

using sspc::engine::HeightMapBuilder;
using sspc::engine::PatchSamples;
using sspc::engine::PatchSupport;
using sspc::engine::RadialGrid;
using sspc::test::CloudRng;

struct BinErrors {
  double max = 0;
  double rms = 0;
};

template <class Height>
BinErrors bin_errors(const RadialGrid& g, const PatchSamples& out, Height&& h) {
  BinErrors e;
  for (int i = 0; i < g.bins(); ++i)
    for (int j = 0; j < g.bins(); ++j) {
      const double r = g.ring_radius(i), t = g.angle(j);
      const double d = out.heights[i * g.bins() + j] - h(r * std::cos(t), r * std::sin(t));
      e.max = std::max(e.max, std::abs(d));
      e.rms += d * d;
    }
  e.rms = std::sqrt(e.rms / g.samples());
  return e;
}

// z of a sphere of radius rs tangent to the plane at the origin.
auto sphere_cap(double rs) {
  return [rs](double u, double v) { return rs - std::sqrt(rs * rs - u * u - v * v); };
}

}  // namespace

TEST_CASE("a paraboloid is resampled at its exact heights", "[geometry][height_map]") {
  const double r = 1.0;
  const RadialGrid g(16, r);
  const HeightMapBuilder builder(g);
  CloudRng rng(61);
  for (double a : {0.0, 0.1, 0.3, -0.45}) {
    auto h = [a](double u, double v) { return a * (u * u + v * v); };
    const auto local = sspc::test::local_height_field(r, r / 40, h, 0.0, rng);
    PatchSamples out;
    builder.build(local, out);
    REQUIRE(out.heights.size() == 256);
    INFO("a = " << a);
    CHECK(out.inliers == static_cast<int>(local.size()));
    // A quadric fits it exactly; only float storage remains.
    CHECK(bin_errors(g, out, h).max < 1e-5 * r);
  }
}

TEST_CASE("a sphere cap of radius 5R is resampled within 1% of R", "[geometry][height_map]") {
  CloudRng rng(62);
  for (double r : {1.0, 0.004}) {
    const RadialGrid g(16, r);
    const HeightMapBuilder builder(g);
    const auto h = sphere_cap(5 * r);
    const auto local = sspc::test::local_height_field(r, r / 40, h, 0.0, rng);
    PatchSamples out;
    builder.build(local, out);
    INFO("R = " << r);
    const BinErrors e = bin_errors(g, out, h);
    CHECK(e.max < 0.01 * r);
    CHECK(e.rms < 0.002 * r);
  }
}

TEST_CASE("a tilted, curved, off-centre sheet keeps within 1% of R", "[geometry][height_map]") {
  CloudRng rng(63);
  const double r = 1.0;
  const RadialGrid g(16, r);
  auto h = [](double u, double v) {
    return 0.05 + 0.2 * u - 0.1 * v + 0.1 * u * v + 0.04 * std::sin(2 * u) * std::cos(1.5 * v);
  };
  const auto local = sspc::test::local_height_field(r, r / 40, h, 0.0, rng);
  PatchSamples out;
  HeightMapBuilder(g).build(local, out);
  CHECK(bin_errors(g, out, h).max < 0.01 * r);
}

TEST_CASE("noise is averaged well below its deviation", "[geometry][height_map]") {
  CloudRng rng(64);
  const double r = 1.0, sigma = 0.01;
  const RadialGrid g(16, r);
  const HeightMapBuilder builder(g);
  const auto h = sphere_cap(5 * r);
  double worst_rms = 0;
  for (int trial = 0; trial < 5; ++trial) {
    // ~5000 points: about 20 per cell of the R/8 detail lattice.
    const auto local = sspc::test::local_height_field(r, r / 40, h, sigma, rng);
    PatchSamples out;
    builder.build(local, out);
    const BinErrors e = bin_errors(g, out, h);
    worst_rms = std::max(worst_rms, e.rms);
    CHECK(e.max < 2 * sigma);
    CHECK(out.inliers >= static_cast<int>(local.size()) - 5);
  }
  CHECK(worst_rms < 0.5 * sigma);
}

TEST_CASE("points off the sheet are rejected", "[geometry][height_map]") {
  CloudRng rng(65);
  const double r = 1.0;
  const RadialGrid g(16, r);
  auto flat = [](double, double) { return 0.0; };
  auto local = sspc::test::local_height_field(r, r / 30, flat, 0.0, rng);
  const int sheet = static_cast<int>(local.size());
  // Outliers half a radius above the plane.
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector2d uv = rng.in_disc(0.6);
    local.emplace_back(uv.x(), uv.y(), 0.5);
  }
  PatchSamples out;
  HeightMapBuilder(g).build(local, out);
  CHECK(out.inliers == sheet);
  CHECK(bin_errors(g, out, flat).max < 1e-6);
}

TEST_CASE("a point stays within eight median residuals of the sheet and goes past them", "[geometry][height_map]") {
  // A flat sheet whose points alternate a above and below it (every
  // residual near a, the median a), and one point at a multiple of a.
  CloudRng rng(66);
  const double r = 1.0, a = 0.01;
  const RadialGrid g(16, r);
  auto flat = [](double, double) { return 0.0; };
  auto sheet = sspc::test::local_height_field(r, r / 30, flat, 0.0, rng);
  for (std::size_t i = 0; i < sheet.size(); ++i) sheet[i].z() = i % 2 ? a : -a;
  const int n = static_cast<int>(sheet.size());
  for (const double multiple : {7.8, 8.2}) {
    INFO("outlier at " << multiple << " a");
    auto local = sheet;
    local.emplace_back(0.1, 0.2, multiple * a);
    PatchSamples out;
    HeightMapBuilder(g).build(local, out);
    CHECK(out.inliers == (multiple < 8 ? n + 1 : n));
  }
  // Residuals all within 1e-3 R keep every point, whatever their median.
  auto fine = sheet;
  for (std::size_t i = 0; i < fine.size(); ++i) fine[i].z() = i % 7 == 0 ? 4e-4 : 1e-6;
  PatchSamples out;
  HeightMapBuilder(g).build(fine, out);
  CHECK(out.inliers == n);
}

TEST_CASE("a full disc has full support in every sector", "[geometry][height_map]") {
  CloudRng rng(66);
  const RadialGrid g(16, 1.0);
  auto flat = [](double, double) { return 0.0; };
  PatchSamples out;
  HeightMapBuilder(g).build(sspc::test::local_height_field(1.0, 1.0 / 30, flat, 0.0, rng), out);
  CHECK(out.support.full());
}

TEST_CASE("a half disc has full extents on its side and none on the other",
          "[geometry][height_map]") {
  CloudRng rng(67);
  const double r = 1.0;
  const RadialGrid g(16, r);
  for (double turn : {0.0, 0.5, 1.25}) {
    // Points at angles strictly within (start, start + pi).
    const double start = turn * std::numbers::pi / 4;
    const Eigen::Vector2d edge(std::cos(start), std::sin(start));
    std::vector<Eigen::Vector3d> local;
    for (int k = 0; k < 4000; ++k) {
      const Eigen::Vector2d uv = rng.in_disc(r);
      if (edge.x() * uv.y() - edge.y() * uv.x() > 1e-3) local.emplace_back(uv.x(), uv.y(), 0.0);
    }
    PatchSamples out;
    HeightMapBuilder(g).build(local, out);
    INFO("half disc starting at " << turn << " pi/4");
    CHECK_FALSE(out.support.full());
    int full_sectors = 0, empty_sectors = 0;
    for (int s = 0; s < PatchSupport::kSectors; ++s) {
      // Sector s covers angles [s, s + 1) * pi/4.
      const double lo = s * std::numbers::pi / 4, hi = (s + 1) * std::numbers::pi / 4;
      // Angles of the sector's ends relative to the start of the half disc.
      auto rel = [&](double a) {
        return std::fmod(a - start + 4 * std::numbers::pi, 2 * std::numbers::pi);
      };
      const double a = rel(lo + 1e-6), b = rel(hi - 1e-6);
      INFO("sector " << s);
      if (a < b && b < std::numbers::pi) {
        ++full_sectors;
        CHECK(out.support.extent[s] == PatchSupport::kLevels);
      }
      if (a < b && a > std::numbers::pi) {
        ++empty_sectors;
        CHECK(out.support.extent[s] <= 1);
      }
    }
    // Whole sectors on each side: 4 when the edge is on a sector boundary.
    CHECK(full_sectors >= 3);
    CHECK(empty_sectors >= 3);
    // Inside the half disc the support contains points, outside it not.
    CHECK(out.support.contains(0.5 * std::cos(start + 1.5), 0.5 * std::sin(start + 1.5), r));
    CHECK_FALSE(out.support.contains(0.5 * std::cos(start - 1.5), 0.5 * std::sin(start - 1.5), r));
  }
}

TEST_CASE("support extents follow the radial reach of the points", "[geometry][height_map]") {
  CloudRng rng(68);
  const double r = 1.0;
  const RadialGrid g(16, r);
  // Reach of 0.3 R everywhere: ceil(0.3 * 8) = 3 levels.
  std::vector<Eigen::Vector3d> local;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector2d uv = rng.in_disc(0.3 * r);
    local.emplace_back(uv.x(), uv.y(), 0.0);
  }
  PatchSamples out;
  HeightMapBuilder(g).build(local, out);
  for (int s = 0; s < PatchSupport::kSectors; ++s) CHECK(out.support.extent[s] == 3);
}

TEST_CASE("an empty neighbourhood gives zero heights and no support", "[geometry][height_map]") {
  const RadialGrid g(8, 1.0);
  PatchSamples out;
  HeightMapBuilder(g).build({}, out);
  REQUIRE(out.heights.size() == 64);
  for (float x : out.heights) CHECK(x == 0.0f);
  CHECK(out.inliers == 0);
  for (auto e : out.support.extent) CHECK(e == 0);
}

TEST_CASE("PatchSupport maps angles to sectors and extents", "[geometry][height_map]") {
  CHECK(PatchSupport::sector_of(1, 1e-9) == 0);
  CHECK(PatchSupport::sector_of(1, -1e-9) == PatchSupport::kSectors - 1);
  CHECK(PatchSupport::sector_of(0, 1) == 2);
  CHECK(PatchSupport::sector_of(-1, -1e-9) == 4);
  PatchSupport s;
  s.extent.fill(PatchSupport::kLevels);
  CHECK(s.full());
  CHECK(s.contains(0.99, 0, 1.0));
  CHECK_FALSE(s.contains(1.01, 0, 1.0));
  s.extent.fill(4);
  CHECK(s.extent_at(0.3, 0.2) == Approx(0.5));
  CHECK(s.contains(0.49, 0, 1.0));
  CHECK_FALSE(s.contains(0.51, 0, 1.0));
}

TEST_CASE("a point's sector is the one its angle falls in, on and near every boundary", "[geometry][height_map]") {
  // sector_of tells most octants from signs and |u| against |v|; it must
  // give what the angle gives everywhere, boundaries and their ulps included.
  const auto by_angle = [](double u, double v) {
    double phi = std::atan2(v, u);
    if (phi < 0) phi += 2 * std::numbers::pi;
    const int s = static_cast<int>(phi * PatchSupport::kSectors / (2 * std::numbers::pi));
    return s >= PatchSupport::kSectors ? PatchSupport::kSectors - 1 : s;
  };
  CloudRng rng(61);
  std::size_t checked = 0, mismatched = 0;
  const auto check = [&](double u, double v) {
    ++checked;
    mismatched += PatchSupport::sector_of(u, v) != by_angle(u, v);
  };
  for (int k = 0; k < 200000; ++k) check(rng.uniform(-1, 1), rng.uniform(-1, 1));
  for (int boundary = 0; boundary < 8; ++boundary) {
    const double angle = boundary * std::numbers::pi / 4;
    for (const double scale : {1e-3, 0.37, 1.0, 250.0})
      for (const double off : {0.0, 1e-16, -1e-16, 1e-12, -1e-12, 1e-7, -1e-7, 2e-6, -2e-6, 1e-4, -1e-4}) {
        const double u = scale * std::cos(angle + off), v = scale * std::sin(angle + off);
        check(u, v);
        check(std::nextafter(u, 2 * u + 1), v);
        check(u, std::nextafter(v, -2 * v - 1));
      }
  }
  for (const double a : {0.5, 3.0}) {
    for (const double u : {a, -a, 0.0})
      for (const double v : {a, -a, 0.0}) check(u, v);  // axes, diagonals and the centre exactly
  }
  CHECK(checked > 200000);
  CHECK(mismatched == 0);
}
