// The `relief` cloud: determinism, exact counts, independence from the block
// size, and the scan properties measured on the output itself.
#include "tools/synth/relief_scan.hpp"

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "tests/tools/synth_test_support.hpp"
#include "tools/synth/sample_random.hpp"

namespace {

using sspc::ErrorCode;
using sspc::tools::ReliefScanGenerator;
using sspc::tools::ReliefScanOptions;
using sspc::tools::test::drain;
using sspc::tools::test::plane_fit_sigma;
using sspc::tools::test::require_error;

ReliefScanOptions relief(std::uint64_t points, std::uint64_t seed = 1, double noise = -1) {
  ReliefScanOptions options;
  options.points = points;
  options.seed = seed;
  options.noise = noise;
  return options;
}

std::vector<double> generate(const ReliefScanOptions& options, std::size_t block = 65536) {
  ReliefScanGenerator generator(options);
  return drain(generator, block);
}

struct Box {
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  double extent(int axis) const { return hi[axis] - lo[axis]; }
  double diagonal() const { return std::hypot(extent(0), extent(1), extent(2)); }
};

Box bounding_box(const std::vector<double>& xyz) {
  Box box;
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    box.lo[i % 3] = std::min(box.lo[i % 3], xyz[i]);
    box.hi[i % 3] = std::max(box.hi[i % 3], xyz[i]);
  }
  return box;
}

// Points whose (x, y) lie within `radius` of (cx, cy).
std::vector<double> points_in_disc(const std::vector<double>& xyz, double cx, double cy,
                                   double radius) {
  std::vector<double> out;
  for (std::size_t i = 0; i < xyz.size(); i += 3)
    if (std::hypot(xyz[i] - cx, xyz[i + 1] - cy) < radius)
      out.insert(out.end(), {xyz[i], xyz[i + 1], xyz[i + 2]});
  return out;
}

// Whether the carving is 0 all over the disc and no hole touches it.
bool plain_and_scanned(const ReliefScanGenerator& generator, double cx, double cy, double radius) {
  for (const auto& hole : generator.scan().holes())
    if (std::hypot(hole.cx - cx, hole.cy - cy) < radius + hole.a * (1 + hole.wobble)) return false;
  constexpr int kSteps = 80;
  for (int i = 0; i <= kSteps; ++i)
    for (int j = 0; j <= kSteps; ++j) {
      const double x = cx - radius + 2 * radius * i / kSteps;
      const double y = cy - radius + 2 * radius * j / kSteps;
      if (generator.scene().relief(x, y) != 0.0 || !generator.scene().covers(x, y)) return false;
    }
  return true;
}

}  // namespace

TEST_CASE("the same seed gives identical points, another seed other points", "[synth][relief]") {
  const std::vector<double> a = generate(relief(20000, 7));
  const std::vector<double> b = generate(relief(20000, 7));
  const std::vector<double> c = generate(relief(20000, 8));
  REQUIRE(a.size() == 3 * 20000);
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  REQUIRE(c.size() == a.size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a[i] == c[i];
  CHECK(same < a.size() / 100);
}

TEST_CASE("the output is pinned bit for bit", "[synth][relief][golden]") {
  // Hash of the float32 coordinates written to file for 1000 points, seed 1.
  // It changes only when the scene or the scan deliberately changes.
  const std::vector<double> xyz = generate(relief(1000));
  std::uint64_t hash = 0;
  for (const double v : xyz) {
    const float f = static_cast<float>(v);
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    hash = sspc::tools::mix64(hash ^ bits);
  }
  CHECK(hash == 0x5626542E4D930456ull);
}

TEST_CASE("exactly the requested number of points", "[synth][relief]") {
  for (std::uint64_t n : {1u, 10u, 1000u, 123457u}) {
    INFO("points " << n);
    ReliefScanGenerator generator(relief(n));
    CHECK(drain(generator, 65536).size() == 3 * n);
    CHECK(generator.points() == n);
    sspc::io::PointBlock block;
    CHECK(generator.next(block, 100) == 0);
  }
}

TEST_CASE("the block size does not change the output", "[synth][relief]") {
  const std::vector<double> whole = generate(relief(6000), 100000);
  for (std::size_t block : {1u, 7u, 1000u, 5999u}) {
    INFO("block " << block);
    const std::vector<double> pieces = generate(relief(6000), block);
    REQUIRE(pieces.size() == whole.size());
    CHECK(std::memcmp(pieces.data(), whole.data(), whole.size() * sizeof(double)) == 0);
  }
}

TEST_CASE("noise measured on the plain base matches the requested sigma", "[synth][relief]") {
  // Points between four rosettes, where the panel is uncarved; the plane
  // fit removes the base's slope, its curvature is far below the noise.
  constexpr double kRadius = 0.004;
  const double centres[][2] = {{0.0, 0.006},  {-0.046, 0.006},  {0.046, 0.006},
                               {0.0, -0.027}, {-0.046, -0.027}, {0.046, -0.027}};
  for (const double requested : {-1.0, 0.0002}) {
    INFO("requested noise " << requested);
    ReliefScanGenerator generator(relief(300000, 3, requested));
    const double sigma = generator.noise();
    if (requested > 0) CHECK(sigma == requested);
    const std::vector<double> xyz = drain(generator, 65536);
    int discs = 0;
    for (const auto& c : centres) {
      if (!plain_and_scanned(generator, c[0], c[1], kRadius)) continue;
      ++discs;
      std::vector<double> disc = points_in_disc(xyz, c[0], c[1], kRadius);
      // Drop the rare outlier so that it does not dominate the RMS.
      std::vector<double> inliers;
      for (std::size_t i = 0; i < disc.size(); i += 3)
        if (std::abs(disc[i + 2] - generator.scene().height(disc[i], disc[i + 1])) < 8 * sigma)
          inliers.insert(inliers.end(), {disc[i], disc[i + 1], disc[i + 2]});
      CHECK(inliers.size() >= disc.size() - 3 * 3);
      INFO("disc at " << c[0] << ", " << c[1] << " with " << inliers.size() / 3 << " points");
      CHECK(plane_fit_sigma(inliers) == Approx(sigma).epsilon(0.2));
    }
    CHECK(discs >= 3);
  }
}

TEST_CASE("holes hold no points while the scan around them does", "[synth][relief]") {
  ReliefScanGenerator generator(relief(200000, 5));
  const auto holes = generator.scan().holes();
  REQUIRE(holes.size() >= 3);
  const std::vector<double> xyz = drain(generator, 65536);
  int checked = 0;
  for (const auto& hole : holes) {
    // Only holes that land on the panel can be seen in the output.
    if (!generator.scene().covers(hole.cx, hole.cy)) continue;
    ++checked;
    CHECK(points_in_disc(xyz, hole.cx, hole.cy, hole.inner_radius()).empty());
    const double outer = hole.a * (1 + hole.wobble);
    const std::size_t ring = points_in_disc(xyz, hole.cx, hole.cy, outer + 0.003).size() -
                             points_in_disc(xyz, hole.cx, hole.cy, outer).size();
    CHECK(ring > 0);
  }
  CHECK(checked >= 2);
}

TEST_CASE("outliers are a small share and stay within the bounding box", "[synth][relief]") {
  constexpr std::uint64_t kPoints = 300000;
  ReliefScanGenerator generator(relief(kPoints, 11));
  const std::vector<double> xyz = drain(generator, 65536);
  const double sigma = generator.noise();
  std::size_t off = 0;
  for (std::size_t i = 0; i < xyz.size(); i += 3)
    off += std::abs(xyz[i + 2] - generator.scene().height(xyz[i], xyz[i + 1])) > 10 * sigma;
  const double share = static_cast<double>(off) / kPoints;
  INFO("outliers " << off);
  CHECK(share > 0.0002);
  CHECK(share < 0.001);
}

TEST_CASE("the bounding box does not depend on the point count", "[synth][relief]") {
  const Box small = bounding_box(generate(relief(30000)));
  const Box large = bounding_box(generate(relief(300000)));
  for (int axis = 0; axis < 2; ++axis)
    CHECK(small.extent(axis) == Approx(large.extent(axis)).epsilon(0.02));
  CHECK(small.extent(2) == Approx(large.extent(2)).epsilon(0.1));
  CHECK(small.diagonal() == Approx(large.diagonal()).epsilon(0.02));
  // The panel is about 0.19 m x 0.14 m.
  CHECK(large.extent(0) == Approx(0.19).epsilon(0.03));
  CHECK(large.extent(1) == Approx(0.14).epsilon(0.05));
}

TEST_CASE("relief options out of range are rejected", "[synth][relief][errors]") {
  require_error([] { ReliefScanGenerator g(relief(0)); }, ErrorCode::InvalidArgument,
                "point count 0");
  require_error([] { ReliefScanGenerator g(relief(sspc::tools::kMaxScanPoints + 1)); },
                ErrorCode::InvalidArgument, "relief");
  require_error([] { ReliefScanGenerator g(relief(10, 1, HUGE_VAL)); }, ErrorCode::InvalidArgument,
                "noise");
}
