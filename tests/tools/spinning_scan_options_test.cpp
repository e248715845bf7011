// The `lidar` cloud's sensor options: how many lasers, how their elevations
// are spread, how high the sensor is mounted, and the rigid motion that
// carries a frame into world coordinates. Measured on the output: each laser
// is a ring seen from where its beam leaves.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "tests/tools/synth_test_support.hpp"
#include "tools/synth/spinning_scan.hpp"
#include "tools/synth/world_pose.hpp"

namespace {

using sspc::ErrorCode;
using sspc::tools::LaserElevations;
using sspc::tools::SpinningScanGenerator;
using sspc::tools::SpinningScanOptions;
using sspc::tools::WorldPose;
using sspc::tools::test::drain;
using sspc::tools::test::require_error;

constexpr double kDegree = std::numbers::pi / 180.0;

SpinningScanOptions exact(int lasers, LaserElevations elevations, std::uint64_t points = 60000) {
  SpinningScanOptions options;
  options.points = points;
  options.seed = 3;
  options.noise = 0;
  options.outlier_share = 0;
  options.lasers = lasers;
  options.elevations = elevations;
  return options;
}

// The laser each point came from, walking the frame in sensor order: a
// rise of the azimuth starts the next laser that returned anything.
std::vector<int> lasers_seen(const std::vector<double>& xyz) {
  std::vector<int> seen;
  double previous = std::numeric_limits<double>::infinity();
  int laser = -1;
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    const double azimuth = std::atan2(xyz[i + 1], xyz[i]);
    if (azimuth > previous || laser < 0) ++laser;
    previous = azimuth;
    seen.push_back(laser);
  }
  return seen;
}

// Elevation of point i seen from (0, 0, z).
double elevation_from(const std::vector<double>& xyz, std::size_t i, double z) {
  return std::atan2(xyz[i + 2] - z, std::hypot(xyz[i], xyz[i + 1]));
}

}  // namespace

TEST_CASE("lidar makes 16, 32, 64 or 128 rings, each on its laser's cone", "[synth][lidar]") {
  for (const int count : {16, 32, 64, 128})
    for (const LaserElevations e : {LaserElevations::Blocks, LaserElevations::Uniform, LaserElevations::Uneven}) {
      INFO(count << " lasers, " << sspc::tools::laser_elevations_name(e));
      SpinningScanGenerator generator(exact(count, e));
      const std::vector<double> xyz = drain(generator, 65536);
      REQUIRE(xyz.size() == 3 * 60000);
      REQUIRE(generator.lasers().size() == count);
      const std::vector<int> seen = lasers_seen(xyz);
      // Every laser sees the street, so the rings number the lasers.
      CHECK(seen.back() + 1 == count);
      double worst = 0;
      for (std::size_t i = 0; i < xyz.size(); i += 3) {
        const auto& laser = generator.lasers()[std::min(seen[i / 3], count - 1)];
        worst = std::max(worst, std::abs(elevation_from(xyz, i, laser.height) - laser.elevation));
      }
      CHECK(worst < 1e-8);
      for (int i = 1; i < count; ++i) CHECK(generator.lasers()[i].elevation < generator.lasers()[i - 1].elevation);
    }
}

TEST_CASE("uneven elevations are denser near the horizon, uniform ones even", "[synth][lidar]") {
  for (const int count : {32, 128}) {
    INFO(count << " lasers");
    const sspc::tools::SpinningLasers uniform(count, LaserElevations::Uniform);
    const sspc::tools::SpinningLasers uneven(count, LaserElevations::Uneven);
    // Same field of view.
    CHECK(uneven[0].elevation == Approx(uniform[0].elevation).margin(0.05 * kDegree));
    CHECK(uneven[count - 1].elevation == Approx(uniform[count - 1].elevation).margin(0.05 * kDegree));
    auto gap_near = [&](const sspc::tools::SpinningLasers& l, double degrees) {
      double best = std::numeric_limits<double>::infinity(), gap = 0;
      for (int i = 1; i < count; ++i) {
        const double mid = (l[i].elevation + l[i - 1].elevation) / 2;
        if (std::abs(mid - degrees * kDegree) < best) best = std::abs(mid - degrees * kDegree), gap = l[i - 1].elevation - l[i].elevation;
      }
      return gap;
    };
    const double even = (uniform[0].elevation - uniform[count - 1].elevation) / (count - 1);
    CHECK(gap_near(uniform, -3) == Approx(even).margin(0.05 * kDegree));
    CHECK(gap_near(uniform, -20) == Approx(even).margin(0.05 * kDegree));
    CHECK(gap_near(uneven, -3) < 0.5 * gap_near(uneven, -20));
    CHECK(gap_near(uneven, -3) < 0.6 * even);
  }
}

TEST_CASE("a mounted sensor puts the origin on the road below it", "[synth][lidar]") {
  SpinningScanOptions options = exact(64, LaserElevations::Blocks, 40000);
  options.mount_height = 1.8;
  SpinningScanGenerator generator(options);
  CHECK(generator.sensor_z() == Approx(1.8));
  CHECK(generator.ground_z() == Approx(0.0).margin(1e-12));
  const std::vector<double> xyz = drain(generator, 65536);
  const std::vector<int> seen = lasers_seen(xyz);
  // The road (the lowest returns near the car) at z = 0, each ring on its
  // cone from 1.8 m up.
  double lowest = std::numeric_limits<double>::infinity(), worst = 0;
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    if (std::hypot(xyz[i], xyz[i + 1]) < 10) lowest = std::min(lowest, xyz[i + 2]);
    const auto& laser = generator.lasers()[std::min(seen[i / 3], 63)];
    worst = std::max(worst, std::abs(elevation_from(xyz, i, 1.8 + laser.height) - laser.elevation));
  }
  CHECK(lowest == Approx(0.0).margin(0.01));
  CHECK(worst < 1e-8);
}

TEST_CASE("the default lidar options keep the HDL-64E frame", "[synth][lidar]") {
  SpinningScanOptions plain;
  plain.points = 5000;
  plain.seed = 2;
  SpinningScanOptions spelled = plain;
  spelled.lasers = 64;
  spelled.elevations = LaserElevations::Blocks;
  SpinningScanGenerator a(plain), b(spelled);
  CHECK(drain(a, 4096) == drain(b, 4096));
  CHECK(a.sensor_z() == 0.0);
}

TEST_CASE("lidar rejects sensor options out of range", "[synth][lidar][errors]") {
  for (const int count : {0, 8, 63, 256}) {
    SpinningScanOptions o = exact(count, LaserElevations::Blocks, 100);
    require_error([&] { SpinningScanGenerator g(o); }, ErrorCode::InvalidArgument, "16, 32, 64 or 128");
  }
  for (const double h : {0.0, -1.0, 11.0, std::numeric_limits<double>::quiet_NaN()}) {
    SpinningScanOptions o = exact(64, LaserElevations::Blocks, 100);
    o.mount_height = h;
    require_error([&] { SpinningScanGenerator g(o); }, ErrorCode::InvalidArgument, "mount height");
  }
}

TEST_CASE("a world pose turns by yaw, pitch and roll, then moves", "[synth][lidar]") {
  const WorldPose pose = WorldPose::parse("100,-200,30.5,0.7,0.02,-0.01", "test");
  sspc::io::PointBlock block;
  block.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 3, -4, 2};
  const std::vector<double> before = block.xyz;
  pose.apply(block);
  CHECK(block.xyz[0] == 100);
  CHECK(block.xyz[1] == -200);
  CHECK(block.xyz[2] == 30.5);
  // Distances are kept (to the synthetic scenes' portable sine, 1e-9); x
  // turns by the yaw in the plane (pitch and roll are small).
  for (std::size_t i = 3; i < before.size(); i += 3) {
    const double moved = std::hypot(block.xyz[i] - 100, block.xyz[i + 1] + 200, block.xyz[i + 2] - 30.5);
    CHECK(moved == Approx(std::hypot(before[i], before[i + 1], before[i + 2])).epsilon(1e-8));
  }
  CHECK(std::atan2(block.xyz[4] + 200, block.xyz[3] - 100) == Approx(0.7).margin(1e-9));
  // The z axis leans by pitch toward +x (turned by yaw) and by roll toward -y.
  const double up[3] = {block.xyz[9] - 100, block.xyz[10] + 200, block.xyz[11] - 30.5};
  CHECK(std::acos(up[2]) == Approx(std::hypot(0.02, 0.01)).epsilon(1e-3));
  const WorldPose moved_only = WorldPose::parse("1,2,3", "test");
  sspc::io::PointBlock one;
  one.xyz = {0.5, 0.25, -1};
  moved_only.apply(one);
  CHECK(one.xyz == std::vector<double>{1.5, 2.25, 2});
}

TEST_CASE("a world pose that is not x,y,z[,yaw,pitch,roll] is refused", "[synth][lidar][errors]") {
  for (const char* text : {"", "1,2", "1,2,3,4", "1,2,3,4,5,6,7", "1,,3", "a,b,c", "1,2,nan", "2e7,0,0", "0,0,0,4,0,0"})
    require_error([&] { WorldPose::parse(text, "test --pose"); }, ErrorCode::InvalidArgument, "test --pose");
}
