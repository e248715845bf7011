// Sensor sweeps: the error bound holds for every input point, a spinning
// sensor's frame codes smaller than on the direct lattice, and a hostile
// stream is refused, never followed.
#include <catch2/catch.hpp>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <vector>

#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/sensor_sweep.hpp"
#include "engine/coding/lattice_point_coder.hpp"
#include "engine/geometry/point_hash_grid.hpp"
#include "error/error.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::Error;
using sspc::ErrorCode;
using sspc::engine::decode_sensor_sweep;
using sspc::engine::encode_sensor_sweep;
using sspc::engine::RangeDecoder;
using sspc::engine::RangeEncoder;
using sspc::test::ring_scan;

const sspc::engine::SensorPose kOrigin{};

struct Swept {
  std::vector<std::uint8_t> bytes;
  std::size_t count = 0;
};

Swept sweep(std::span<const double> xyz, double max_error, const std::array<double, 3>& origin = {0, 0, 0}) {
  RangeEncoder enc;
  Swept s;
  s.count = encode_sensor_sweep(enc, xyz, {origin, {}}, sspc::engine::direct_step_for(max_error), {max_error}).count;
  s.bytes = enc.finish();
  return s;
}

std::vector<double> unsweep(const Swept& s, double max_error) {
  RangeDecoder dec(s.bytes, "test sweep");
  std::vector<double> out = decode_sensor_sweep(dec, s.count, sspc::engine::direct_step_for(max_error), false);
  REQUIRE(dec.at_exact_end());
  return out;
}

// How many input points have no decoded point within `radius`.
std::size_t uncovered(std::span<const double> input, const std::vector<double>& decoded, double radius) {
  const sspc::engine::PointHashGrid grid(decoded, radius);
  std::size_t missed = 0;
  for (std::size_t i = 0; i < input.size(); i += 3) missed += !grid.any_within(&input[i], radius);
  return missed;
}

std::size_t lattice_bytes(std::span<const double> xyz, double max_error) {
  const double step = sspc::engine::direct_step_for(max_error);
  std::vector<sspc::engine::LatticeCell> cells;
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    sspc::engine::LatticeCell c;
    for (int a = 0; a < 3; ++a) c[a] = static_cast<std::uint32_t>(std::floor((xyz[i + a] + 64) / step));
    cells.push_back(c);
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  RangeEncoder enc;
  sspc::engine::encode_lattice_points(enc, cells, 21);
  return enc.finish().size();
}

}  // namespace

TEST_CASE("the angle step never moves a point by more than half a range step across the ray") {
  for (const std::int64_t k : {std::int64_t{0}, std::int64_t{1}, std::int64_t{7}, std::int64_t{1000},
                               std::int64_t{123456}, std::int64_t{1} << 24}) {
    INFO("range index " << k);
    const double radians = static_cast<double>(sspc::engine::sweep_angle_step(k)) * 2 * std::numbers::pi /
                           4294967296.0;
    CHECK(radians <= 1.0 / static_cast<double>(k + 1));
    // Rounding down to whole units costs a share of a unit in the step.
    if (k <= 123456) CHECK(radians >= 0.999 / static_cast<double>(k + 1));
  }
  CHECK(sspc::engine::sweep_angle_step(sspc::engine::kMaxSweepRange) == 1);
}

TEST_CASE("every point of a sensor's frame lies within the error of the swept points") {
  const std::vector<double> scan = ring_scan(16, 900, 0.01, 3);
  for (const double max_error : {0.005, 0.02, 0.08}) {
    INFO("max error " << max_error);
    const Swept s = sweep(scan, max_error);
    REQUIRE(s.count > 0);
    CHECK(s.count <= scan.size() / 3);
    const std::vector<double> decoded = unsweep(s, max_error);
    REQUIRE(decoded.size() == 3 * s.count);
    CHECK(uncovered(scan, decoded, max_error) == 0);
    // Nothing decodes far from the scan either.
    CHECK(uncovered(decoded, scan, max_error) == 0);
  }
}

TEST_CASE("a sensor's frame codes smaller as sweeps than as lattice cells") {
  const std::vector<double> scan = ring_scan(16, 900, 0.01, 4);
  for (const double max_error : {0.005, 0.02}) {
    INFO("max error " << max_error);
    const Swept s = sweep(scan, max_error);
    REQUIRE(s.count > 0);
    CHECK(s.bytes.size() < lattice_bytes(scan, max_error));
  }
}

TEST_CASE("the swept bytes do not depend on the order of the input points") {
  const std::vector<double> scan = ring_scan(8, 400, 0.01, 5);
  std::vector<std::size_t> order(scan.size() / 3);
  std::iota(order.begin(), order.end(), 0);
  sspc::test::CloudRng rng(6);
  for (std::size_t i = order.size() - 1; i > 0; --i) std::swap(order[i], order[rng.below(i + 1)]);
  std::vector<double> shuffled;
  for (const std::size_t i : order) shuffled.insert(shuffled.end(), &scan[3 * i], &scan[3 * i + 3]);
  CHECK(sweep(shuffled, 0.02).bytes == sweep(scan, 0.02).bytes);
}

TEST_CASE("a sensor away from the origin is swept around its own position") {
  std::vector<double> scan = ring_scan(8, 400, 0.01, 7);
  const std::array<double, 3> origin = {1000.5, -250.25, 31};
  for (std::size_t i = 0; i < scan.size(); ++i) scan[i] += origin[i % 3];
  const Swept s = sweep(scan, 0.02, origin);
  REQUIRE(s.count > 0);
  CHECK(uncovered(scan, unsweep(s, 0.02), 0.02) == 0);
}

TEST_CASE("a sweep is declined for too few points and leaves the encoder as it was") {
  const std::vector<double> scan = ring_scan(2, 31, 0.01, 8);  // 62 points
  RangeEncoder enc;
  enc.encode_raw_bits(5, 3);
  RangeEncoder before = enc;
  CHECK(encode_sensor_sweep(enc, scan, kOrigin, 0.01, {0.01}).count == 0);
  CHECK(enc.finish() == before.finish());
}

TEST_CASE("a sweep is declined when a range is past what the stream holds") {
  std::vector<double> scan = ring_scan(8, 100, 0.01, 9);
  scan[0] = 1e12;  // 2^31 range steps of 1e-3 are 2.1e6
  RangeEncoder enc;
  CHECK(encode_sensor_sweep(enc, scan, kOrigin, 1e-3, {1e-3}).count == 0);
}

TEST_CASE("a swept stream that is cut or asks for more points is refused") {
  const std::vector<double> scan = ring_scan(8, 400, 0.01, 10);
  const Swept s = sweep(scan, 0.02);
  REQUIRE(s.count > 0);
  const double step = sspc::engine::direct_step_for(0.02);
  SECTION("twice the points coded") {
    // (One point too many may hide in the zeros the encoder left implicit;
    // the tile's count, under its checksum, is what says how many.)
    RangeDecoder dec(s.bytes, "test sweep");
    bool refused = false;
    try {
      decode_sensor_sweep(dec, 2 * s.count, step, false);
      refused = !dec.at_exact_end();
    } catch (const Error& e) {
      refused = e.code() == ErrorCode::Corrupted || e.code() == ErrorCode::Truncated;
    }
    CHECK(refused);
  }
  SECTION("the stream cut in half") {
    const std::vector<std::uint8_t> half(s.bytes.begin(), s.bytes.begin() + s.bytes.size() / 2);
    RangeDecoder dec(half, "test sweep");
    CHECK_THROWS_AS(decode_sensor_sweep(dec, s.count, step, false), Error);
  }
}

TEST_CASE("a swept stream whose origin is not finite is corrupt") {
  RangeEncoder enc;
  enc.encode_raw_bits(std::bit_cast<std::uint64_t>(std::numeric_limits<double>::quiet_NaN()), 64);
  enc.encode_raw_bits(0, 64);
  enc.encode_raw_bits(0, 64);
  enc.encode_raw_bits(0, 32);
  const std::vector<std::uint8_t> bytes = enc.finish();
  RangeDecoder dec(bytes, "test sweep");
  try {
    decode_sensor_sweep(dec, 1, 0.01, false);
    FAIL("a NaN origin was accepted");
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::Corrupted);
    CHECK(std::string(e.what()).find("origin") != std::string::npos);
  }
}

TEST_CASE("random bytes decode as a sweep to an error or to bounded points, nothing worse") {
  sspc::test::CloudRng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint8_t> bytes(40 + rng.below(200));
    for (auto& b : bytes) b = static_cast<std::uint8_t>(rng.below(256));
    RangeDecoder dec(bytes, "random sweep");
    try {
      const std::vector<double> out = decode_sensor_sweep(dec, 50, 0.01, false);
      CHECK(out.size() == 150);
    } catch (const Error& e) {
      CHECK((e.code() == ErrorCode::Corrupted || e.code() == ErrorCode::Truncated));
    }
  }
}

namespace {

// The ring scan carried to a sensor at `pose` (its frame turned by the tilt).
std::vector<double> posed_scan(const sspc::engine::SensorPose& pose) {
  std::vector<double> scan = ring_scan(8, 400, 0.01, 12);
  const sspc::engine::SweepFrame frame(pose);
  for (std::size_t i = 0; i < scan.size(); i += 3) {
    frame.to_world(&scan[i], &scan[i]);
    for (int a = 0; a < 3; ++a) scan[i + a] += pose.origin[static_cast<std::size_t>(a)];
  }
  return scan;
}

}  // namespace

TEST_CASE("a tilted sensor's sweeps carry its pose and keep the error", "[codec][sensor_sweep]") {
  const sspc::engine::SensorPose pose{{512300.5, 4181200.25, 37.5}, {-0.0205, 0.0089}};
  const std::vector<double> scan = posed_scan(pose);
  const double max_error = 0.02, step = sspc::engine::direct_step_for(max_error);
  RangeEncoder enc;
  const std::size_t count = encode_sensor_sweep(enc, scan, pose, step, {max_error}).count;
  REQUIRE(count > 0);
  const std::vector<std::uint8_t> bytes = enc.finish();
  RangeDecoder dec(bytes, "test sweep");
  const std::vector<double> out = decode_sensor_sweep(dec, count, step, true);
  CHECK(dec.at_exact_end());
  CHECK(uncovered(scan, out, max_error) == 0);
  // Around the upright pose at the same place the rings smear across the
  // elevation bins: the tilted sweep is the smaller.
  RangeEncoder upright;
  const auto plain = encode_sensor_sweep(upright, scan, {pose.origin, {}}, step, {max_error});
  if (plain.count > 0) CHECK(bytes.size() < upright.finish().size());
}

TEST_CASE("a tilted sweep whose tilt is out of bounds, zero or not finite is corrupt", "[codec][sensor_sweep]") {
  for (const double tilt : {2.0, -1.6, 0.0, std::numeric_limits<double>::quiet_NaN()}) {
    RangeEncoder enc;
    for (int a = 0; a < 3; ++a) enc.encode_raw_bits(0, 64);
    enc.encode_raw_bits(std::bit_cast<std::uint64_t>(tilt), 64);
    enc.encode_raw_bits(0, 64);
    enc.encode_raw_bits(0, 32);
    const std::vector<std::uint8_t> bytes = enc.finish();
    RangeDecoder dec(bytes, "test sweep");
    INFO("tilt " << tilt);
    try {
      decode_sensor_sweep(dec, 1, 0.01, true);
      FAIL("a bad tilt was accepted");
    } catch (const Error& e) {
      CHECK(e.code() == ErrorCode::Corrupted);
      CHECK(std::string(e.what()).find("tilt") != std::string::npos);
    }
  }
  // A tilted pose's origin is bounded too.
  RangeEncoder enc;
  enc.encode_raw_bits(std::bit_cast<std::uint64_t>(1e300), 64);
  const std::vector<std::uint8_t> bytes = enc.finish();
  RangeDecoder dec(bytes, "test sweep");
  CHECK(sspc::test::code_of([&] { decode_sensor_sweep(dec, 1, 0.01, true); }) == ErrorCode::Corrupted);
}

TEST_CASE("a subset's sweep codes the same bytes as its points copied out", "[codec][sensor_sweep]") {
  const sspc::engine::SensorPose upright{{3.5, -2.25, 1.5}, {}};
  const sspc::engine::SensorPose tilted{{512300.5, 4181200.25, 37.5}, {-0.0205, 0.0089}};
  for (const sspc::engine::SensorPose& pose : {upright, tilted}) {
    const std::vector<double> scan = posed_scan(pose);
    const double max_error = 0.02, step = sspc::engine::direct_step_for(max_error);
    // Every third point left out, and the nearest half: a split's far part
    // and a mask with no order to it.
    std::vector<bool> keep(scan.size() / 3);
    std::vector<double> kept;
    for (std::size_t i = 0; i < keep.size(); ++i) {
      const double dx = scan[3 * i] - pose.origin[0], dy = scan[3 * i + 1] - pose.origin[1];
      keep[i] = i % 3 != 0 && std::hypot(dx, dy) > 6;
      if (keep[i]) kept.insert(kept.end(), &scan[3 * i], &scan[3 * i + 3]);
    }
    REQUIRE(kept.size() / 3 >= sspc::engine::kMinSweepPoints);
    const sspc::engine::SweepPoints all(scan, pose, step);
    for (const double bin : {0.0, 0.1, 0.4}) {
      INFO("tilted " << pose.tilted() << ", bin " << bin);
      RangeEncoder copied, subset;
      const auto a = encode_sensor_sweep(copied, kept, pose, step, {max_error, SIZE_MAX, bin});
      const auto b = encode_sensor_sweep(subset, all.subset(keep), {max_error, SIZE_MAX, bin});
      REQUIRE(a.count > 0);
      CHECK(b.count == a.count);
      CHECK(b.bin_degrees == a.bin_degrees);
      CHECK(subset.finish() == copied.finish());
    }
  }
}
