// The decoded point count stays within ±10 % of the input's, through the
// whole pipeline, at the default and at the settings the bench sweeps
// (--error 8x the measured noise, --max-error 2x to 0.25x the default's
// direct coding distance), on clouds where most points are coded directly
// and lattice cells or sweeps would otherwise each stand for several: a
// spinning LiDAR frame, one with fewer rings and returns off its own
// vehicle (a tenth of them exact copies), a few airborne scan lines, and a
// relief.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"
#include "tests/tools/synth_test_support.hpp"
#include "tools/synth/relief_scan.hpp"
#include "tools/synth/spinning_scan.hpp"

namespace {

struct Decoded {
  std::size_t points = 0;
  double error = 0;         // the noise the default measured
  double direct_error = 0;  // the default's direct coding distance
};

Decoded round_trip(const std::vector<double>& xyz, std::optional<double> error, std::optional<double> max_error) {
  sspc::test::ScratchDir dir("point-count");
  sspc::test::write_ply(dir.file("in.ply"), xyz);
  sspc::streaming::CompressOptions c;
  c.inputs = {dir.file("in.ply")};
  c.output = dir.file("out.sspc");
  c.threads = 2;
  c.codec.error = error;
  c.codec.max_error = max_error;
  const auto report = sspc::streaming::compress_file(c);
  sspc::streaming::DecompressOptions d;
  d.input = c.output;
  d.output = dir.file("out.ply");
  sspc::streaming::decompress_file(d);
  return {sspc::test::read_ply_points(d.output).size() / 3, report.params.target_error, report.params.direct_error};
}

// Every setting of the sweep that the cloud's size allows in a test.
void check_counts(const std::vector<double>& xyz) {
  const double n = static_cast<double>(xyz.size() / 3);
  const Decoded base = round_trip(xyz, std::nullopt, std::nullopt);
  CHECK(static_cast<double>(base.points) == Approx(n).epsilon(0.1));
  const std::size_t at_error = round_trip(xyz, 8 * base.error, std::nullopt).points;
  CHECK(static_cast<double>(at_error) == Approx(n).epsilon(0.1));
  for (const double f : {2.0, 0.5, 0.25}) {
    INFO("--max-error " << f << " x the direct distance");
    const std::size_t bound = round_trip(xyz, std::nullopt, f * base.direct_error).points;
    CHECK(static_cast<double>(bound) == Approx(n).epsilon(0.1));
  }
}

std::vector<double> spinning_frame(std::uint64_t points, std::uint64_t seed) {
  sspc::tools::SpinningScanOptions options;
  options.points = points;
  options.seed = seed;
  sspc::tools::SpinningScanGenerator generator(options);
  return sspc::tools::test::drain(generator, 1 << 14);
}

}  // namespace

TEST_CASE("a spinning LiDAR frame decodes to about its own point count", "[tools][count]") {
  check_counts(spinning_frame(30000, 3));
}

TEST_CASE("a frame with every other ring and returns off its vehicle keeps its count", "[tools][count]") {
  const std::vector<double> frame = spinning_frame(40000, 4);
  // Every other laser: the generator writes laser after laser, each from
  // behind the car round to it again.
  std::vector<double> xyz;
  int laser = 0;
  double previous = 0;
  for (std::size_t i = 0; i < frame.size(); i += 3) {
    const double azimuth = std::atan2(frame[i + 1], frame[i]);
    if (i > 0 && azimuth - previous > 3) ++laser;
    previous = azimuth;
    if (laser % 2 == 0) xyz.insert(xyz.end(), &frame[i], &frame[i + 3]);
  }
  // A quarter of the frame off the roof within a metre of the sensor, and
  // a tenth of it exact copies of those returns.
  sspc::test::CloudRng rng(5);
  const std::size_t rings = xyz.size() / 3, roof = rings / 3;
  std::vector<double> near;
  for (std::size_t k = 0; k < roof; ++k) {
    const double azimuth = rng.uniform(-std::numbers::pi, std::numbers::pi), r = rng.uniform(0.35, 0.95);
    near.insert(near.end(), {r * std::cos(azimuth), r * std::sin(azimuth), -0.25 + 0.003 * rng.normal()});
  }
  for (std::size_t k = 0; k < (rings + roof) / 10; ++k) {
    const std::size_t j = 3 * (k * 7919 % roof);
    near.insert(near.end(), {near[j], near[j + 1], near[j + 2]});
  }
  xyz.insert(xyz.end(), near.begin(), near.end());
  check_counts(xyz);
}

TEST_CASE("a few airborne scan lines, all coded directly, keep their count", "[tools][count]") {
  // Five lines 1.2 apart, a point every 0.5 along 100: a strip too narrow
  // for a patch, as a LAS sample of one flight line's edge.
  sspc::test::CloudRng rng(6);
  std::vector<double> xyz;
  for (int line = 0; line < 5; ++line)
    for (int k = 0; k < 200; ++k)
      xyz.insert(xyz.end(), {0.5 * k + rng.uniform(-0.1, 0.1), 1.2 * line + rng.uniform(-0.1, 0.1),
                             0.3 * std::sin(0.01 * k) + 0.02 * rng.normal()});
  check_counts(xyz);
}

TEST_CASE("a relief decodes to about its own point count", "[tools][count]") {
  sspc::tools::ReliefScanGenerator generator(sspc::tools::ReliefScanOptions{30000, 8, -1});
  check_counts(sspc::tools::test::drain(generator, 1 << 14));
}

TEST_CASE("a ground under tree crowns of scattered points keeps its count", "[tools][count]") {
  // Vegetation as an airborne scan sees it: a ground of 160 x 160 points
  // 0.25 apart, and twelve crowns of 1,500 points each spread through the
  // volume of a ball 3 across at 6 over it. Patches of every orientation
  // fit inside a crown, and each once measured its density from all the
  // points in its disc (1.35 x the count at --max-error 2x).
  sspc::test::CloudRng rng(7);
  std::vector<double> xyz;
  for (int i = 0; i < 160; ++i)
    for (int j = 0; j < 160; ++j)
      xyz.insert(xyz.end(), {0.25 * i + rng.uniform(-0.08, 0.08), 0.25 * j + rng.uniform(-0.08, 0.08),
                             0.02 * rng.normal()});
  for (int t = 0; t < 12; ++t) {
    const double cx = 4 + (t % 4) * 10 + rng.uniform(-1, 1), cy = 6 + (t / 4) * 13 + rng.uniform(-1, 1);
    for (int k = 0; k < 1500;) {
      const double x = rng.uniform(-1, 1), y = rng.uniform(-1, 1), z = rng.uniform(-1, 1);
      if (x * x + y * y + z * z > 1) continue;
      xyz.insert(xyz.end(), {cx + 3 * x, cy + 3 * y, 6 + 3 * z});
      ++k;
    }
  }
  check_counts(xyz);
}
