// A real range scan (the Stanford bunny, bun000, metres) through compression
// at 0.1 mm: point count, D2 and the trimmed Hausdorff distance. Skipped
// when the shared data directory is absent.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/metrics/cloud_metrics.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"

TEST_CASE("the bunny scan compresses to within 0.2 mm", "[codec][real_scan]") {
  const std::string input = std::string(SSPC_SHARED_DATA) + "/bunny-bun000-scan.ply";
  if (!std::filesystem::exists(input)) {
    WARN("skipped: " << input << " is absent");
    return;
  }
  sspc::test::ScratchDir dir("bunny");
  sspc::streaming::CompressOptions c;
  c.inputs = {input};
  c.output = dir.file("bunny.sspc");
  c.threads = 2;
  c.codec.error = 0.0001;
  const sspc::streaming::CompressionReport cr = sspc::streaming::compress_file(c);
  sspc::streaming::DecompressOptions d;
  d.input = c.output;
  d.output = dir.file("bunny.ply");
  d.threads = 2;
  const sspc::streaming::DecompressionReport dr = sspc::streaming::decompress_file(d);

  const std::vector<double> original = sspc::test::read_ply_points(input);
  const std::vector<double> decoded = sspc::test::read_ply_points(d.output);
  REQUIRE(decoded.size() / 3 == dr.points_out);
  const double n_in = static_cast<double>(original.size() / 3);
  const sspc::engine::CloudMetrics m = sspc::engine::compare_clouds(original, decoded);
  INFO("R " << cr.params.radius << ", seeds " << cr.seeds << ", uncovered " << cr.uncovered
            << ", bytes " << cr.bytes << ", points " << n_in << " -> " << dr.points_out
            << ", D1 " << m.d1_rmse << ", D2 " << m.d2_rmse << ", trimmed Hausdorff "
            << m.hausdorff_trimmed << ", Hausdorff " << m.hausdorff);
  CHECK(cr.points_in == original.size() / 3);
  CHECK(std::abs(static_cast<double>(dr.points_out) - n_in) <= 0.1 * n_in);
  CHECK(m.d2_rmse < 0.0002);
  CHECK(m.hausdorff_trimmed < cr.params.radius / 2);
}
