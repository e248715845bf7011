// The `lidar` cloud: exact counts, determinism, independence from the block
// size, and what a frame of a spinning 64-laser sensor in a street must
// show, measured on the output itself: rings on the lasers' cones in sensor
// order, ranges within reach, the street's surfaces hit exactly.
#include "tools/synth/spinning_scan.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include "tests/tools/synth_test_support.hpp"
#include "tools/synth/sample_random.hpp"

namespace {

using sspc::ErrorCode;
using sspc::tools::kLidarMaxRange;
using sspc::tools::kSpinningLasers;
using sspc::tools::kStreetGroundZ;
using sspc::tools::SpinningScanGenerator;
using sspc::tools::SpinningScanOptions;
using sspc::tools::test::drain;
using sspc::tools::test::require_error;

SpinningScanOptions lidar(std::uint64_t points, std::uint64_t seed = 1) {
  SpinningScanOptions options;
  options.points = points;
  options.seed = seed;
  return options;
}

SpinningScanOptions exact(std::uint64_t points, std::uint64_t seed = 1) {
  SpinningScanOptions options = lidar(points, seed);
  options.noise = 0;
  options.outlier_share = 0;
  return options;
}

std::vector<double> generate(const SpinningScanOptions& options, std::size_t block = 65536) {
  SpinningScanGenerator generator(options);
  return drain(generator, block);
}

double horizontal(const std::vector<double>& xyz, std::size_t i) {
  return std::hypot(xyz[i], xyz[i + 1]);
}

double range(const std::vector<double>& xyz, std::size_t i) {
  return std::sqrt(xyz[i] * xyz[i] + xyz[i + 1] * xyz[i + 1] + xyz[i + 2] * xyz[i + 2]);
}

// Offsets (into xyz) where each ring starts: within a ring the azimuth only
// falls, from behind the car round to behind it again, so a rise starts the
// next ring.
std::vector<std::size_t> ring_starts(const std::vector<double>& xyz) {
  std::vector<std::size_t> starts;
  double previous = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    const double azimuth = std::atan2(xyz[i + 1], xyz[i]);
    if (starts.empty() || azimuth > previous) starts.push_back(i);
    previous = azimuth;
  }
  return starts;
}

}  // namespace

TEST_CASE("lidar gives exactly the requested number of points", "[synth][lidar]") {
  for (const std::uint64_t n :
       {std::uint64_t{1}, std::uint64_t{1000}, std::uint64_t{123457}, std::uint64_t{300000}}) {
    INFO("points " << n);
    SpinningScanGenerator generator(lidar(n, 3));
    const std::vector<double> xyz = drain(generator, 10000);
    CHECK(xyz.size() == 3 * n);
    CHECK(generator.emitted() == n);
    CHECK(generator.candidates() >= n);
    sspc::io::PointBlock block;
    CHECK(generator.next(block, 100) == 0);
    CHECK(block.size() == 0);
    CHECK(std::all_of(xyz.begin(), xyz.end(), [](double v) { return std::isfinite(v); }));
  }
}

TEST_CASE("lidar is a function of the seed alone", "[synth][lidar]") {
  const std::vector<double> a = generate(lidar(30000, 7));
  CHECK(a == generate(lidar(30000, 7)));
  const std::vector<double> b = generate(lidar(30000, 8));
  REQUIRE(b.size() == a.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != b[i];
  CHECK(differ > a.size() * 9 / 10);
}

TEST_CASE("lidar does not depend on the block size", "[synth][lidar]") {
  const std::vector<double> whole = generate(lidar(50000, 2), 65536);
  for (const std::size_t block : {std::size_t{1}, std::size_t{1000}, std::size_t{4096}}) {
    INFO("block " << block);
    const std::vector<double> part = generate(lidar(50000, 2), block);
    REQUIRE(part.size() == whole.size());
    CHECK(std::memcmp(part.data(), whole.data(), whole.size() * sizeof(double)) == 0);
  }
}

TEST_CASE("lidar sweeps about as finely as an HDL-64E at 10 Hz", "[synth][lidar]") {
  const SpinningScanGenerator frame(lidar(120000));
  CHECK(frame.columns() > 1500);
  CHECK(frame.columns() < 3000);
  CHECK(frame.spacing() == Approx(frame.azimuth_pitch() * 10.0));
  CHECK(frame.noise() == Approx(0.02));
  CHECK(frame.max_range() == kLidarMaxRange);
  // Twice the points, twice the columns: the scene stays the same street.
  const SpinningScanGenerator twice(lidar(240000));
  CHECK(static_cast<double>(twice.columns()) ==
        Approx(2.0 * static_cast<double>(frame.columns())).epsilon(0.02));
}

TEST_CASE("lidar returns lie within reach and below the top laser", "[synth][lidar]") {
  SpinningScanGenerator generator(lidar(200000, 5));
  const std::vector<double> xyz = drain(generator, 65536);
  const sspc::tools::SpinningLasers& lasers = generator.lasers();
  const double top = std::tan(lasers[0].elevation);
  // Gaussian deviates of this generator never exceed 8.6 sigma.
  const double farthest = kLidarMaxRange + lasers.highest() + 9.0 * generator.noise();
  double nearest = std::numeric_limits<double>::infinity(), reach = 0, above_top = -1e300;
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    const double r = range(xyz, i);
    nearest = std::min(nearest, r);
    reach = std::max(reach, r);
    above_top = std::max(above_top, xyz[i + 2] - lasers.highest() - top * horizontal(xyz, i));
  }
  CHECK(reach <= farthest);
  CHECK(reach > 0.9 * kLidarMaxRange);  // the far street is in range
  CHECK(nearest > 1.0);                 // nothing at the sensor itself
  CHECK(above_top <= 1e-9);
  for (int i = 1; i < kSpinningLasers; ++i) CHECK(lasers[i].elevation < lasers[i - 1].elevation);
  constexpr double kDegree = std::numbers::pi / 180.0;
  CHECK(lasers[0].elevation == Approx(2.0 * kDegree).margin(0.001));
  CHECK(lasers[kSpinningLasers - 1].elevation == Approx(-24.8 * kDegree).margin(0.001));
}

TEST_CASE("lidar points come ring by ring, each on its laser's cone", "[synth][lidar]") {
  SpinningScanGenerator generator(lidar(150000, 9));
  const std::vector<double> xyz = drain(generator, 65536);
  const std::vector<std::size_t> starts = ring_starts(xyz);
  REQUIRE(starts.size() == kSpinningLasers);
  const sspc::tools::SpinningLasers& lasers = generator.lasers();
  std::size_t near_higher = 0, compared = 0;
  for (int ring = 0; ring < kSpinningLasers; ++ring) {
    INFO("ring " << ring);
    const std::size_t end = ring + 1 < kSpinningLasers ? starts[ring + 1] : xyz.size();
    CHECK(end - starts[ring] > 3 * 300);  // every laser sees the street
    // Seen from its own origin the beam keeps its elevation exactly; noise
    // and spurious returns move a point along the beam only.
    double worst = 0, near_sum = 0, far_sum = 0;
    std::size_t near = 0, far = 0;
    for (std::size_t i = starts[ring]; i < end; i += 3) {
      const double rho = horizontal(xyz, i);
      const double own = std::atan2(xyz[i + 2] - lasers[ring].height, rho);
      worst = std::max(worst, std::abs(own - lasers[ring].elevation));
      const double seen = std::atan2(xyz[i + 2], rho);  // from the sensor's origin
      if (rho < 8.0) {
        near_sum += seen;
        ++near;
      } else if (rho > 16.0) {
        far_sum += seen;
        ++far;
      }
    }
    CHECK(worst < 1e-8);
    if (near > 20 && far > 20) {
      ++compared;
      near_higher += near_sum / static_cast<double>(near) > far_sum / static_cast<double>(far);
    }
  }
  // From the origin a ring looks a little higher close by, as in calibrated data.
  CHECK(compared > 5);
  CHECK(near_higher == compared);
}

TEST_CASE("lidar hits the street's surfaces exactly", "[synth][lidar]") {
  SpinningScanGenerator generator(exact(150000, 4));
  const sspc::tools::StreetScene& street = generator.scene();
  const std::vector<double> xyz = drain(generator, 65536);
  const double n = static_cast<double>(xyz.size() / 3);
  std::size_t road = 0, sidewalk = 0, facade = 0, glass = 0, car = 0, column = 0;
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    const double x = xyz[i], y = xyz[i + 1], z = xyz[i + 2];
    if (std::abs(z - kStreetGroundZ) < 1e-9) ++road;
    if (std::abs(z - kStreetGroundZ - sspc::tools::kStreetKerbHeight) < 1e-9) ++sidewalk;
    for (const sspc::tools::StreetBuilding& b : street.buildings()) {
      if (x < b.box.lo[0] || x > b.box.hi[0]) continue;
      facade += std::abs(y - b.face_y()) < 1e-9;
      glass += std::abs(y - (b.face_y() + b.side * b.recess)) < 1e-9;
    }
    for (const sspc::tools::StreetBox& box : street.boxes()) {
      if (box.surface != sspc::tools::StreetSurface::Car) continue;
      bool inside = true;
      for (int a = 0; a < 3; ++a)
        inside = inside && xyz[i + a] > box.lo[a] - 1e-9 && xyz[i + a] < box.hi[a] + 1e-9;
      car += inside;
    }
    for (const sspc::tools::StreetCylinder& c : street.cylinders())
      column += c.surface == sspc::tools::StreetSurface::Pole &&
                std::abs(std::hypot(x - c.x, y - c.y) - c.radius) < 1e-6;
  }
  CHECK(road / n > 0.3);
  CHECK(sidewalk / n > 0.03);
  CHECK(facade / n > 0.05);
  CHECK(glass > 100);
  CHECK(car > 500);
  CHECK(column > 50);
}

TEST_CASE("the street's bearing index changes no hit", "[synth][lidar]") {
  const sspc::tools::StreetScene street(12);
  sspc::tools::SplitMix64 rng(99);
  std::size_t hits = 0;
  for (int i = 0; i < 200000; ++i) {
    const double azimuth = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double elevation = rng.uniform(-0.5, 0.1);
    const sspc::tools::StreetRay ray{
        {0.0, 0.0, rng.uniform(0.0, 0.2)},
        {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
         std::sin(elevation)}};
    const sspc::tools::StreetHit indexed = street.cast(ray, kLidarMaxRange);
    const sspc::tools::StreetHit all = street.cast_all(ray, kLidarMaxRange);
    REQUIRE(indexed.range == all.range);
    REQUIRE(indexed.surface == all.surface);
    hits += all.hit() && all.surface != sspc::tools::StreetSurface::Road;
  }
  CHECK(hits > 50000);
}

TEST_CASE("lidar noise lies along the beam with the sigma asked for", "[synth][lidar]") {
  // Noise and spurious returns are drawn after every decision about which
  // shots return, so the noisy frame pairs point by point with the exact one.
  const std::vector<double> clean = generate(exact(100000, 6));
  SpinningScanOptions noisy = exact(100000, 6);
  noisy.noise = 0.03;
  const std::vector<double> xyz = generate(noisy);
  REQUIRE(xyz.size() == clean.size());
  double sum = 0, sum2 = 0, off_beam = 0;
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    const double d = range(xyz, i) - range(clean, i);
    sum += d;
    sum2 += d * d;
    off_beam = std::max(
        off_beam, std::abs(std::atan2(xyz[i + 1], xyz[i]) - std::atan2(clean[i + 1], clean[i])));
  }
  const double n = static_cast<double>(xyz.size() / 3);
  CHECK(std::abs(sum / n) < 0.001);
  CHECK(std::sqrt(sum2 / n) == Approx(0.03).epsilon(0.03));
  CHECK(off_beam < 1e-9);
}

TEST_CASE("lidar rejects options out of range", "[synth][lidar][errors]") {
  require_error([] { SpinningScanGenerator g(lidar(0)); }, ErrorCode::InvalidArgument,
                "point count");
  require_error([] { SpinningScanGenerator g(lidar(20'000'000'000ull)); },
                ErrorCode::InvalidArgument, "point count");
  SpinningScanOptions odd = lidar(10);
  odd.outlier_share = -0.01;
  require_error([&] { SpinningScanGenerator g(odd); }, ErrorCode::InvalidArgument, "outlier share");
  odd.outlier_share = 0.6;
  require_error([&] { SpinningScanGenerator g(odd); }, ErrorCode::InvalidArgument, "outlier share");
  SpinningScanOptions noisy = lidar(10);
  noisy.noise = std::numeric_limits<double>::quiet_NaN();
  require_error([&] { SpinningScanGenerator g(noisy); }, ErrorCode::InvalidArgument, "noise");
  noisy.noise = 0.5;
  require_error([&] { SpinningScanGenerator g(noisy); }, ErrorCode::InvalidArgument, "0.25 m");
  SpinningScanGenerator g(lidar(10));
  sspc::io::PointBlock block;
  require_error([&] { g.next(block, 0); }, ErrorCode::InvalidArgument, "block of 0");
}

TEST_CASE("lidar output is pinned bit for bit", "[synth][lidar]") {
  // Any change to the sensor, the street or the randomness shows here; both
  // use only exactly rounded arithmetic, so every machine gets this value.
  std::uint64_t hash = 0xCBF29CE484222325ull;  // FNV-1a over the doubles' bytes
  for (const double v : generate(lidar(5000))) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    for (int byte = 0; byte < 8; ++byte) {
      hash ^= (bits >> (8 * byte)) & 0xFF;
      hash *= 0x100000001B3ull;
    }
  }
  CHECK(hash == 0xA87AFD573B21F8E5ull);
}
