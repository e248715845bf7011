// The sensor locator: it finds where a spinning sensor stood (and how it
// leaned) from a frame carried into world coordinates, and finds no sensor
// in clouds that are no sensor's frame.
#include "engine/codec/sensor_locator.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "tests/geometry/test_cloud.hpp"
#include "tools/synth/relief_scan.hpp"
#include "tests/tools/synth_test_support.hpp"
#include "tools/synth/spinning_scan.hpp"
#include "tools/synth/world_pose.hpp"

namespace {

using sspc::engine::locate_sensor;
using sspc::engine::SensorPose;

// A synthetic street frame of `lasers` lasers, its sensor 1.8 m over the
// road, carried by `pose`.
std::vector<double> posed_frame(int lasers, sspc::tools::LaserElevations elevations, const sspc::tools::WorldPose& pose) {
  sspc::tools::SpinningScanOptions o;
  o.points = static_cast<std::uint64_t>(lasers) * 1875;  // 120 K for 64, as a sensor's columns
  o.seed = 7;
  o.lasers = lasers;
  o.elevations = elevations;
  o.mount_height = 1.8;
  return sspc::tools::test::posed_frame(o, pose);
}

// The spin axis of a located pose (Ry(b)·Rx(a)·z).
std::array<double, 3> axis_of(const SensorPose& p) {
  const double a = p.tilt[0], b = p.tilt[1];
  return {std::sin(b) * std::cos(a), -std::sin(a), std::cos(b) * std::cos(a)};
}

}  // namespace

// The lasers' beams leave from 0.03 to 0.2 m above the sensor's origin, so
// the cones' common apex is only that well defined in height; across, the
// rings pin it to centimetres.
constexpr double kPlaceTolerance = 0.05, kHeightTolerance = 0.25;
// A lean is found to within a few tenths of a degree (the beams' spread
// again): what the sweeps' elevation bins (0.1 degree and up) need.
constexpr double kTiltTolerance = 0.006;

TEST_CASE("the locator finds a sensor moved into world coordinates", "[codec][sensor_locator]") {
  const sspc::tools::WorldPose pose({512300.5, 4181200.25, 35.7}, 0, 0, 0);
  for (const int lasers : {16, 32, 64, 128}) {
    for (const auto elevations : {sspc::tools::LaserElevations::Blocks, sspc::tools::LaserElevations::Uniform,
                                  sspc::tools::LaserElevations::Uneven}) {
      INFO(lasers << " lasers, " << sspc::tools::laser_elevations_name(elevations));
      const auto found = locate_sensor(posed_frame(lasers, elevations, pose));
      REQUIRE(found);
      CHECK(std::abs(found->origin[0] - 512300.5) < kPlaceTolerance);
      CHECK(std::abs(found->origin[1] - 4181200.25) < kPlaceTolerance);
      CHECK(std::abs(found->origin[2] - (35.7 + 1.8)) < kHeightTolerance);
      // An upright sensor stays upright (the form older readers know).
      CHECK_FALSE(found->tilted());
    }
  }
}

TEST_CASE("the locator finds how a tilted sensor leaned", "[codec][sensor_locator]") {
  const sspc::tools::WorldPose pose({512300.5, 4181200.25, 35.7}, 0.7, 0.02, -0.01);
  sspc::io::PointBlock up;
  up.xyz = {0, 0, 0, 0, 0, 1.8};
  pose.apply(up);
  const double truth[3] = {(up.xyz[3] - up.xyz[0]) / 1.8, (up.xyz[4] - up.xyz[1]) / 1.8, (up.xyz[5] - up.xyz[2]) / 1.8};
  for (const int lasers : {32, 64, 128}) {
    INFO(lasers << " lasers");
    const auto found = locate_sensor(posed_frame(lasers, sspc::tools::LaserElevations::Uneven, pose));
    REQUIRE(found);
    CHECK(found->tilted());
    const std::array<double, 3> axis = axis_of(*found);
    const double dot = axis[0] * truth[0] + axis[1] * truth[1] + axis[2] * truth[2];
    CHECK(std::acos(std::min(1.0, dot)) < kTiltTolerance);  // radians between the axes
    // (A lean a little off moves the apex a little.)
    CHECK(std::hypot(found->origin[0] - up.xyz[3], found->origin[1] - up.xyz[4]) < 2 * kPlaceTolerance);
    CHECK(std::abs(found->origin[2] - up.xyz[5]) < kHeightTolerance);
  }
}

TEST_CASE("the locator finds no sensor in clouds that are no sensor's frame", "[codec][sensor_locator]") {
  sspc::tools::ReliefScanOptions o;
  o.points = 60000;
  o.seed = 3;
  sspc::tools::ReliefScanGenerator relief(o);
  std::vector<double> xyz;
  sspc::io::PointBlock block;
  while (relief.next(block, 65536) > 0) xyz.insert(xyz.end(), block.xyz.begin(), block.xyz.end());
  CHECK_FALSE(locate_sensor(xyz));
  sspc::test::CloudRng rng(5);
  std::vector<double> cube;
  for (int i = 0; i < 3 * 20000; ++i) cube.push_back(rng.uniform(-30, 30));
  CHECK_FALSE(locate_sensor(cube));
  CHECK_FALSE(locate_sensor(std::vector<double>(3 * 100, 1.0)));  // too few
}

TEST_CASE("rings are sharpest seen from the sensor", "[codec][sensor_locator]") {
  const std::vector<double> scan = sspc::test::ring_scan(32, 1000, 0.01, 3);
  constexpr double kBin = 0.04 * 3.141592653589793 / 180;
  const double at_sensor = sspc::engine::ring_concentration(scan, {}, kBin);
  CHECK(at_sensor == Approx(1.0 / 32).epsilon(0.05));  // 32 sharp rings: 1/32 of the pairs share one
  // (The scan's walls stand round the sensor, so a height off keeps the
  // rings sharp; a step aside or a lean smears them.)
  CHECK(sspc::engine::ring_concentration(scan, {{0.5, 0, 0}, {}}, kBin) < 0.5 * at_sensor);
  CHECK(sspc::engine::ring_concentration(scan, {{0, -0.3, 0}, {}}, kBin) < 0.5 * at_sensor);
  CHECK(sspc::engine::ring_concentration(scan, {{}, {0.01, 0}}, kBin) < 0.5 * at_sensor);
}
