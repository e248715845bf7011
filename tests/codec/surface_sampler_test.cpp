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

TEST_CASE("a competitor takes the points up to the sheet tolerance, inclusive, and none past it",
          "[codec][sampler]") {
  // Patch 1's seed is nearer to half of patch 0's disc and its sheet lies
  // `offset` above: within the tolerance it takes that half, past it none.
  // Near the tolerance the height bounds cannot tell, and the projection
  // itself answers.
  const double radius = 1.0, h = 0.05, tolerance = 0.125;
  const RadialGrid grid(16, radius);
  for (const double scale : {0.5, 1 - 1e-6, 1 - 1e-12, 1.0, 1 + 1e-12, 1 + 1e-6, 2.0}) {
    const double offset = tolerance * scale;
    INFO("offset " << offset);
    const std::vector<DecodedPatch> patches{flat_patch(grid, {0, 0, 0}), flat_patch(grid, {0.5, 0, offset})};
    const SurfaceSampler sampler(patches, grid, tolerance);
    std::vector<double> xyz;
    sampler.sample(0, h, xyz);
    const std::vector<DecodedPatch> alone{patches[0]};
    const std::size_t expected = offset <= tolerance ? owned_lattice_points(patches, 0, radius, h)
                                                     : owned_lattice_points(alone, 0, radius, h);
    CHECK(xyz.size() / 3 == expected);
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

namespace {

// Patches on a jittered grid of seeds 0.6 apart, tilted a little, with
// uneven heights and some clipped supports, and a few on a second sheet:
// they compete, blend and refuse one another's points as a tile's do.
std::vector<DecodedPatch> uneven_patches(const RadialGrid& grid, std::uint64_t seed) {
  sspc::test::CloudRng rng(seed);
  std::vector<DecodedPatch> patches;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      const bool upper = rng.coin(0.15);
      DecodedPatch p = flat_patch(grid, {0.6 * i + rng.uniform(-0.2, 0.2), 0.6 * j + rng.uniform(-0.2, 0.2),
                                         (upper ? 0.5 : 0.0) + rng.uniform(-0.03, 0.03)});
      const Eigen::Vector3d n = Eigen::Vector3d(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), 1).normalized();
      p.frame.t1 = Eigen::Vector3d::UnitY().cross(n).normalized();
      p.frame.t2 = n.cross(p.frame.t1);
      p.frame.n = n;
      for (float& h : p.heights) h = static_cast<float>(rng.uniform(-0.04, 0.04));
      for (auto& e : p.support.extent)
        e = static_cast<std::uint8_t>(rng.coin(0.2) ? rng.below(sspc::engine::PatchSupport::kLevels + 1)
                                                    : sspc::engine::PatchSupport::kLevels);
      patches.push_back(std::move(p));
    }
  return patches;
}

// Every patch's points on `sampler`, with the lattice point of each.
struct Sampled {
  std::vector<std::vector<double>> xyz;
  std::vector<std::vector<std::uint32_t>> lattice;
};

Sampled sample_all(const SurfaceSampler& sampler, double h) {
  Sampled out;
  out.xyz.resize(sampler.patch_count());
  out.lattice.resize(sampler.patch_count());
  for (std::size_t s = 0; s < sampler.patch_count(); ++s) sampler.sample(s, h, out.xyz[s], {0, 0}, &out.lattice[s]);
  return out;
}

// The silenced among the competitors of s on `sampler`.
std::vector<std::uint32_t> silenced_among(const SurfaceSampler& sampler, std::size_t s,
                                          const std::vector<DecodedPatch>& patches) {
  std::vector<std::uint32_t> gone;
  for (const std::uint32_t c : sampler.competitors(s))
    if (!patches[c].emits) gone.push_back(c);
  return gone;
}

}  // namespace

TEST_CASE("resampling after patches are silenced gives the full rebuild's points to the bit", "[codec][sampler]") {
  const double radius = 1.0, h = 0.1, tolerance = 0.125;
  const RadialGrid grid(16, radius);
  for (const std::uint64_t seed : {7u, 8u, 9u}) {
    INFO("seed " << seed);
    std::vector<DecodedPatch> patches = uneven_patches(grid, seed);
    const SurfaceSampler before(patches, grid, tolerance);
    const Sampled earlier = sample_all(before, h);
    // Silence a fifth of the patches, then sample on a sampler without them.
    sspc::test::CloudRng rng(seed + 100);
    for (DecodedPatch& p : patches) p.emits = !rng.coin(0.2);
    std::vector<std::vector<std::uint32_t>> gone(patches.size());
    for (std::size_t s = 0; s < patches.size(); ++s) gone[s] = silenced_among(before, s, patches);
    SurfaceSampler after(patches, grid, tolerance);
    after.add_lattice(h);
    const Sampled full = sample_all(after, h);
    std::size_t resampled = 0, moved = 0;
    for (std::size_t s = 0; s < patches.size(); ++s) {
      if (!patches[s].emits || gone[s].empty()) continue;
      ++resampled;
      std::vector<double> xyz;
      std::vector<std::uint32_t> lattice;
      after.resample(s, h, {0, 0}, gone[s], {earlier.xyz[s], earlier.lattice[s]}, xyz, &lattice);
      INFO("patch " << s);
      REQUIRE(xyz == full.xyz[s]);  // bitwise: the same doubles in the same order
      REQUIRE(lattice == full.lattice[s]);
      moved += xyz != earlier.xyz[s];
    }
    // The silencing changed the surface: the comparison is not of unchanged points.
    CHECK(resampled > 20);
    CHECK(moved > 10);
  }
}

TEST_CASE("resampling keeps the earlier points far from the silenced patches", "[codec][sampler]") {
  const double radius = 1.0, h = 0.1, tolerance = 0.125;
  const RadialGrid grid(16, radius);
  std::vector<DecodedPatch> patches = uneven_patches(grid, 11);
  const SurfaceSampler before(patches, grid, tolerance);
  const std::size_t s = 27;  // inside the grid of seeds
  std::vector<double> xyz;
  std::vector<std::uint32_t> lattice;
  before.sample(s, h, xyz, {0, 0}, &lattice);
  REQUIRE(!xyz.empty());
  // Silence the competitor nearest s: s takes over points near it, and its
  // points beyond R of it must come from `earlier` (here marked) unchanged.
  const auto competitors = before.competitors(s);
  REQUIRE(!competitors.empty());
  std::uint32_t nearest = competitors[0];
  const auto seed_distance = [&](std::uint32_t c) {
    return (patches[c].frame.origin - patches[s].frame.origin).norm();
  };
  for (const std::uint32_t c : competitors)
    if (seed_distance(c) < seed_distance(nearest)) nearest = c;
  patches[nearest].emits = false;
  const SurfaceSampler after(patches, grid, tolerance);
  std::vector<double> marked = xyz;
  for (double& x : marked) x += 1000;
  std::vector<double> again;
  const std::vector<std::uint32_t> gone{nearest};
  after.resample(s, h, {0, 0}, gone, {marked, lattice}, again);
  std::size_t kept = 0, sampled = 0;
  for (std::size_t p = 0; p < again.size(); p += 3) {
    const Eigen::Vector3d q(again[p], again[p + 1], again[p + 2]);
    const bool from_earlier = q.x() > 500;
    kept += from_earlier;
    sampled += !from_earlier;
    // A kept point is far from the silenced seed, one sampled again near
    // it (blending moves a point off its lattice point by less than 0.1).
    const Eigen::Vector3d at = from_earlier ? Eigen::Vector3d(q - Eigen::Vector3d::Constant(1000)) : q;
    const double d = (at - patches[nearest].frame.origin).norm();
    if (from_earlier)
      CHECK(d > radius - 0.1);
    else
      CHECK(d <= radius + 0.1);
  }
  CHECK(kept > 0);
  CHECK(sampled > 0);
}
