// SurfaceSampler on flat patches, where ownership and blending have exact
// answers: a lone patch emits its lattice disc, coplanar patches split the
// plane by nearest seed without doubling, and a patch on another sheet
// (beyond the tolerance) neither competes nor blends.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "engine/codec/surface_sampler.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::engine::DecodedPatch;
using sspc::engine::RadialGrid;
using sspc::engine::SurfaceSampler;

DecodedPatch flat_patch(const RadialGrid& grid, const Eigen::Vector3d& origin) {
  DecodedPatch p;
  p.frame.origin = origin;
  p.heights.assign(static_cast<std::size_t>(grid.samples()), 0.0f);
  p.support.extent.fill(sspc::engine::PatchSupport::kLevels);
  return p;
}

// Lattice points i*h, j*h of patch s's frame (axes x, y) within R of its
// origin, kept when no other patch origin is strictly nearer (ties: lower
// index wins), as the sampler defines ownership among coplanar patches.
std::size_t owned_lattice_points(const std::vector<DecodedPatch>& patches, std::size_t s,
                                 double radius, double h) {
  const int m = static_cast<int>(radius / h);
  std::size_t count = 0;
  for (int j = -m; j <= m; ++j)
    for (int i = -m; i <= m; ++i) {
      const double u = i * h, v = j * h;
      if (u * u + v * v > radius * radius) continue;
      const Eigen::Vector3d q = patches[s].frame.origin + Eigen::Vector3d(u, v, 0);
      const double own = (q - patches[s].frame.origin).squaredNorm();
      bool owned = true;
      for (std::size_t c = 0; c < patches.size() && owned; ++c) {
        if (c == s) continue;
        const double d = (q - patches[c].frame.origin).squaredNorm();
        if (d > radius * radius) continue;
        owned = !(d < own || (d == own && c < s));
      }
      count += owned;
    }
  return count;
}

}  // namespace

TEST_CASE("a lone flat patch emits its lattice disc", "[codec][sampler]") {
  const double radius = 1.0, h = 0.1;
  const RadialGrid grid(16, radius);
  const std::vector<DecodedPatch> patches{flat_patch(grid, {2, 3, 4})};
  const SurfaceSampler sampler(patches, grid, 0.125);
  std::vector<double> xyz;
  sampler.sample(0, h, xyz);
  REQUIRE(xyz.size() / 3 == owned_lattice_points(patches, 0, radius, h));
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    REQUIRE(xyz[i + 2] == Approx(4).margin(1e-12));
    REQUIRE(std::hypot(xyz[i] - 2, xyz[i + 1] - 3) <= radius + 1e-12);
  }
  CHECK(sampler.owned_area(0, 0.01) == Approx(std::numbers::pi * radius * radius).epsilon(0.01));
}

TEST_CASE("coplanar patches split the plane by nearest seed", "[codec][sampler]") {
  const double radius = 1.0, h = 0.07;
  const RadialGrid grid(16, radius);
  std::vector<DecodedPatch> patches;
  for (const Eigen::Vector3d& o : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.9, 0.1, 0),
                                   Eigen::Vector3d(0.4, 0.8, 0), Eigen::Vector3d(3, 0, 0)})
    patches.push_back(flat_patch(grid, o));
  const SurfaceSampler sampler(patches, grid, 0.125);
  double area = 0;
  for (std::size_t s = 0; s < patches.size(); ++s) {
    std::vector<double> xyz;
    sampler.sample(s, h, xyz);
    INFO("patch " << s);
    CHECK(xyz.size() / 3 == owned_lattice_points(patches, s, radius, h));
    // Flat predictions agree, so blending leaves the lattice points in place.
    for (std::size_t i = 0; i < xyz.size(); i += 3) REQUIRE(std::abs(xyz[i + 2]) < 1e-12);
    area += sampler.owned_area(s, 0.01);
  }
  // The owned regions tile the union of the discs: three overlapping, one apart.
  CHECK(area < 4 * std::numbers::pi * radius * radius * 0.8);
  CHECK(area > 2 * std::numbers::pi * radius * radius);
}

TEST_CASE("a patch on another sheet neither competes nor blends", "[codec][sampler]") {
  const double radius = 1.0, h = 0.1, tolerance = 0.125;
  const RadialGrid grid(16, radius);
  // Two parallel sheets 0.3 apart (beyond the tolerance), seeds 0.2 apart in-plane.
  std::vector<DecodedPatch> patches{flat_patch(grid, {0, 0, 0}), flat_patch(grid, {0.2, 0, 0.3})};
  const SurfaceSampler sampler(patches, grid, tolerance);
  const std::vector<DecodedPatch> alone0{patches[0]}, alone1{patches[1]};
  for (std::size_t s = 0; s < 2; ++s) {
    std::vector<double> xyz;
    sampler.sample(s, h, xyz);
    CHECK(xyz.size() / 3 == owned_lattice_points(s == 0 ? alone0 : alone1, 0, radius, h));
    for (std::size_t i = 0; i < xyz.size(); i += 3) REQUIRE(xyz[i + 2] == Approx(0.3 * s).margin(1e-12));
  }
}

TEST_CASE("overlapping tilted predictions are blended between the sheets", "[codec][sampler]") {
  // Patch 1 sits 0.05 above patch 0 (within the tolerance): points patch 0
  // owns in the overlap move up toward patch 1's surface, never past it.
  const double radius = 1.0, h = 0.1;
  const RadialGrid grid(16, radius);
  std::vector<DecodedPatch> patches{flat_patch(grid, {0, 0, 0}), flat_patch(grid, {0.8, 0, 0.05})};
  const SurfaceSampler sampler(patches, grid, 0.125);
  std::vector<double> xyz;
  sampler.sample(0, h, xyz);
  std::size_t lifted = 0;
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    REQUIRE(xyz[i + 2] >= -1e-12);
    REQUIRE(xyz[i + 2] <= 0.05 + 1e-12);
    lifted += xyz[i + 2] > 1e-6;
  }
  CHECK(lifted > 10);
}
