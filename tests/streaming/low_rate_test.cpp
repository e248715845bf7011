// The low-rate end: a larger --error keeps lowering the rate. Past a few
// times the noise the patch radius grows with the error
// (engine::radius_growth_for_error), so the patches' fixed cost falls with
// their count instead of leaving a floor once the coefficients are few.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/metrics/cloud_metrics.hpp"
#include "io/container_reader.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

struct ErrorRun {
  std::uint64_t bytes = 0;
  double error = 0;   // the file's target accuracy E
  double radius = 0;  // the file's R
  double direct_error = 0;  // past it from the patches, the file codes a point directly
  double d2_rmse = 0;
  double points_ratio = 0;
};

// Compresses dir's in.ply at `error` (none: the default), decodes it and
// measures the output against `input`.
ErrorRun run_at(const sspc::test::ScratchDir& dir, const std::vector<double>& input, std::optional<double> error) {
  sspc::streaming::CompressOptions o;
  o.inputs = {dir.file("in.ply")};
  o.output = dir.file("out.sspc");
  std::filesystem::remove(o.output);
  o.threads = 2;
  o.codec.error = error;
  const sspc::streaming::CompressionReport report = sspc::streaming::compress_file(o);
  sspc::streaming::DecompressOptions d;
  d.input = o.output;
  d.output = dir.file("decoded.ply");
  std::filesystem::remove(d.output);
  sspc::streaming::decompress_file(d);
  const sspc::engine::CloudMetrics m = sspc::engine::compare_clouds(input, sspc::test::read_ply_points(d.output));
  const auto reader = sspc::io::ContainerReader::open_file(o.output);
  return {reader.file_size(),       report.params.target_error, report.params.radius,
          report.params.direct_error, m.d2_rmse,
          static_cast<double>(m.points_test) / static_cast<double>(m.points_ref)};
}

}  // namespace

TEST_CASE("a larger error gives fewer bytes over 1 to 32 times the noise", "[streaming][codec][low_rate]") {
  sspc::test::ScratchDir dir("low-rate");
  const std::vector<double> input = sspc::test::make_relief(220, 0.05, 2027).noisy;
  sspc::test::write_ply(dir.file("in.ply"), input);
  const ErrorRun base = run_at(dir, input, std::nullopt);
  const double noise = base.error;
  ErrorRun previous = base;
  // At 64x this relief is 1,639 bytes against 1,611 at 32x: not yet
  // monotone there (docs/results.md, "the low-rate end").
  for (double multiple : {1.0, 2.0, 4.0, 8.0, 16.0, 32.0}) {
    const ErrorRun r = run_at(dir, input, multiple * noise);
    INFO(multiple << "x the noise " << noise << ": E " << r.error << ", R " << r.radius << ", " << r.bytes
                  << " bytes (before " << previous.bytes << "), D2 " << r.d2_rmse << ", points out/in "
                  << r.points_ratio);
    CHECK(r.error == multiple * noise);
    if (multiple == 1.0)
      CHECK(r.bytes == base.bytes);  // the default is the noise it measured
    else
      CHECK(r.bytes < previous.bytes);
    // The patches' radius never shrinks as the error grows.
    CHECK(r.radius >= previous.radius);
    // The distance the file states it codes every point within (patches, or
    // directly past it) holds on the point-to-plane error; the error asked
    // for, against the input's own noise of about one E at 1x, holds too.
    CHECK(r.d2_rmse <= r.direct_error);
    CHECK(r.d2_rmse <= std::max(2.0 * noise, r.error));
    CHECK(r.points_ratio > 0.9);
    CHECK(r.points_ratio < 1.1);
    previous = r;
  }
  // Past the density's radius at the large end, not held at it.
  CHECK(previous.radius > 2 * base.radius);
}
