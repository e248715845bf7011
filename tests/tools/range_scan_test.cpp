// The scanner on analytic scenes, where every property has a closed-form
// answer: grid geometry, jitter bound, noise, exact counts, holes, outliers.
#include "tools/synth/range_scan.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "tests/tools/synth_test_support.hpp"
#include "tools/synth/sample_random.hpp"

namespace {

using sspc::ErrorCode;
using sspc::tools::HeightRange;
using sspc::tools::HeightScene;
using sspc::tools::PlaneRect;
using sspc::tools::RangeScan;
using sspc::tools::RangeScanOptions;
using sspc::tools::test::drain;
using sspc::tools::test::require_error;

// z = kLevel over the unit square, all of it visible.
class FlatScene final : public HeightScene {
 public:
  static constexpr double kLevel = 0.5;
  std::string name() const override { return "flat"; }
  PlaneRect extent() const override { return {0.0, 1.0, 0.0, 1.0}; }
  bool covers(double, double) const override { return true; }
  double height(double, double) const override { return kLevel; }
  HeightRange outlier_band() const override { return {0.0, 1.0}; }
};

// A disc of radius 0.3 at the centre of the unit square.
class DiscScene final : public HeightScene {
 public:
  std::string name() const override { return "disc"; }
  PlaneRect extent() const override { return {0.0, 1.0, 0.0, 1.0}; }
  bool covers(double x, double y) const override {
    return (x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5) < 0.09;
  }
  double height(double x, double) const override { return x; }
  HeightRange outlier_band() const override { return {0.2, 0.8}; }
};

RangeScanOptions clean(std::uint64_t points) {
  RangeScanOptions options;
  options.points = points;
  options.noise = 0.0;
  options.outlier_share = 0.0;
  options.holes = 0;
  return options;
}

}  // namespace

TEST_CASE("splitmix64 matches its reference outputs", "[synth][random]") {
  // First outputs of splitmix64 seeded with 0 (Vigna's reference generator).
  sspc::tools::SplitMix64 rng(0);
  CHECK(rng.next_u64() == 0xE220A8397B1DCDAFull);
  CHECK(rng.next_u64() == 0x6E789E6AA1B965F4ull);
  CHECK(rng.next_u64() == 0x06C45D188009454Full);
}

TEST_CASE("uniform and normal deviates have the right moments", "[synth][random]") {
  sspc::tools::SplitMix64 rng(12345);
  constexpr int kCount = 200000;
  double sum_u = 0, sum_n = 0, sum_n2 = 0, sum_n4 = 0;
  for (int i = 0; i < kCount; ++i) {
    const double u = rng.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum_u += u;
    const double n = rng.normal();
    sum_n += n;
    sum_n2 += n * n;
    sum_n4 += n * n * n * n;
  }
  CHECK(sum_u / kCount == Approx(0.5).margin(0.005));
  CHECK(sum_n / kCount == Approx(0.0).margin(0.01));
  CHECK(sum_n2 / kCount == Approx(1.0).margin(0.02));
  CHECK(sum_n4 / kCount == Approx(3.0).margin(0.1));  // Gaussian kurtosis
}

TEST_CASE("a fully covered scene keeps every grid node, jittered within bounds", "[synth][scan]") {
  FlatScene scene;
  RangeScan scan(scene, clean(10000));
  const auto& grid = scan.grid();
  CHECK(scan.candidates() == grid.rows * grid.cols);
  CHECK(scan.candidates() >= 10000);
  CHECK(scan.candidates() < 10000 * 1.03);
  CHECK(grid.spacing == Approx(0.01).epsilon(0.02));
  const std::vector<double> xyz = drain(scan, 999);
  REQUIRE(xyz.size() == 3 * 10000);
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    const double col = (xyz[i] - grid.x0) / grid.spacing;
    const double row = (xyz[i + 1] - grid.y0) / grid.spacing;
    REQUIRE(std::abs(col - std::round(col)) <= 0.2 + 1e-9);
    REQUIRE(std::abs(row - std::round(row)) <= 0.2 + 1e-9);
    REQUIRE(xyz[i + 2] == FlatScene::kLevel);
  }
}

TEST_CASE("noise on a flat scene has the requested sigma", "[synth][scan]") {
  FlatScene scene;
  RangeScanOptions options = clean(40000);
  options.noise = 0.01;
  RangeScan scan(scene, options);
  const std::vector<double> xyz = drain(scan, 4096);
  double sum = 0, sum2 = 0;
  for (std::size_t i = 2; i < xyz.size(); i += 3) {
    const double r = xyz[i] - FlatScene::kLevel;
    sum += r;
    sum2 += r * r;
  }
  const double n = static_cast<double>(xyz.size() / 3);
  CHECK(sum / n == Approx(0.0).margin(0.0003));
  CHECK(std::sqrt(sum2 / n) == Approx(0.01).epsilon(0.03));
}

TEST_CASE("default noise is a fifth of the spacing", "[synth][scan]") {
  FlatScene scene;
  RangeScanOptions options = clean(2500);
  options.noise = -1.0;
  RangeScan scan(scene, options);
  CHECK(scan.noise() == 0.2 * scan.spacing());
}

TEST_CASE("exactly the requested count comes out of a partly covered scene", "[synth][scan]") {
  DiscScene scene;
  for (std::uint64_t n : {1u, 2u, 10u, 777u, 5000u}) {
    INFO("points " << n);
    RangeScan scan(scene, clean(n));
    const std::vector<double> xyz = drain(scan, 64);
    CHECK(xyz.size() == 3 * n);
    CHECK(scan.emitted() == n);
    for (std::size_t i = 0; i < xyz.size(); i += 3) {
      REQUIRE(scene.covers(xyz[i], xyz[i + 1]));
      REQUIRE(xyz[i + 2] == xyz[i]);  // height(x, y) = x, no noise
    }
    sspc::io::PointBlock block;
    CHECK(scan.next(block, 10) == 0);
    CHECK(block.size() == 0);
  }
}

TEST_CASE("the grid is fine enough and not much finer", "[synth][scan]") {
  DiscScene scene;
  RangeScan scan(scene, clean(20000));
  CHECK(scan.candidates() >= 20000);
  CHECK(scan.candidates() <= 20000 * 1.02);
  // Disc area pi 0.09 over the spacing squared, to within the surplus.
  const double expected = std::sqrt(3.14159265358979 * 0.09 / 20000.0);
  CHECK(scan.spacing() == Approx(expected).epsilon(0.02));
}

TEST_CASE("no point falls in a hole", "[synth][scan]") {
  FlatScene scene;
  RangeScanOptions options = clean(30000);
  options.holes = 5;
  RangeScan scan(scene, options);
  REQUIRE(scan.holes().size() == 5);
  const std::vector<double> xyz = drain(scan, 5000);
  REQUIRE(xyz.size() == 3 * 30000);
  for (const auto& hole : scan.holes()) {
    std::size_t inside = 0, near = 0;
    const double r = hole.inner_radius();
    for (std::size_t i = 0; i < xyz.size(); i += 3) {
      const double d = std::hypot(xyz[i] - hole.cx, xyz[i + 1] - hole.cy);
      inside += hole.contains(xyz[i], xyz[i + 1]) || d < r;
      near += d < hole.a * (1 + hole.wobble) + 0.05;
    }
    CHECK(inside == 0);
    CHECK(near > 0);
  }
  // The holes removed what their area predicts: the grid has more nodes.
  CHECK(scan.candidates() < scan.grid().rows * scan.grid().cols);
}

TEST_CASE("outliers are the requested share, off the surface, inside the band", "[synth][scan]") {
  DiscScene scene;
  RangeScanOptions options = clean(20000);
  options.outlier_share = 0.25;
  RangeScan scan(scene, options);
  const std::vector<double> xyz = drain(scan, 3000);
  std::size_t off = 0;
  const double nearest = 0.05 * (0.8 - 0.2);
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    const double residual = std::abs(xyz[i + 2] - xyz[i]);
    if (residual == 0.0) continue;
    ++off;
    REQUIRE(xyz[i + 2] >= 0.2);
    REQUIRE(xyz[i + 2] <= 0.8);
    // Away by at least the nearest offset unless clamped onto the band.
    const bool clamped = xyz[i + 2] == 0.2 || xyz[i + 2] == 0.8;
    REQUIRE((clamped || residual >= nearest * (1 - 1e-12)));
  }
  CHECK(static_cast<double>(off) / 20000 == Approx(0.25).margin(0.015));
}

TEST_CASE("scan options out of range are rejected", "[synth][scan][errors]") {
  FlatScene scene;
  require_error([&] { RangeScan(scene, clean(0)); }, ErrorCode::InvalidArgument, "flat");
  require_error([&] { RangeScan(scene, clean(sspc::tools::kMaxScanPoints + 1)); },
                ErrorCode::InvalidArgument, "point count");
  RangeScanOptions options = clean(100);
  options.noise = std::nan("");
  require_error([&] { RangeScan(scene, options); }, ErrorCode::InvalidArgument, "noise");
  options.noise = 2.0;  // larger than the scene
  require_error([&] { RangeScan(scene, options); }, ErrorCode::InvalidArgument, "noise");
  options = clean(100);
  options.outlier_share = 0.6;
  require_error([&] { RangeScan(scene, options); }, ErrorCode::InvalidArgument, "outlier");
  options = clean(100);
  options.holes = -1;
  require_error([&] { RangeScan(scene, options); }, ErrorCode::InvalidArgument, "hole");
  RangeScan scan(scene, clean(100));
  sspc::io::PointBlock block;
  require_error([&] { scan.next(block, 0); }, ErrorCode::InvalidArgument, "0 points");
}
