// File to container to file through streaming::compress_file and
// decompress_file: generated noisy clouds come back with their point count
// and within their noise, and the bytes do not depend on threads or runs.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "engine/metrics/cloud_metrics.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::streaming::CompressionReport;
using sspc::streaming::CompressOptions;
using sspc::streaming::DecompressionReport;
using sspc::streaming::DecompressOptions;
using sspc::test::same_file_bytes;

CompressionReport compress(const std::string& in, const std::string& out, int threads, double error) {
  CompressOptions o;
  o.inputs = {in};
  o.output = out;
  o.threads = threads;
  o.codec.error = error;
  return sspc::streaming::compress_file(o);
}

DecompressionReport decompress(const std::string& in, const std::string& out, int threads) {
  DecompressOptions o;
  o.input = in;
  o.output = out;
  o.threads = threads;
  return sspc::streaming::decompress_file(o);
}

// Compresses at error = sigma, decompresses, and checks count and distance.
void check_accuracy(const sspc::test::NoisyCloud& cloud, double sigma, const std::string& tag) {
  sspc::test::ScratchDir dir(tag);
  const std::string input = dir.file("in.ply");
  sspc::test::write_ply(input, cloud.noisy);
  const CompressionReport c = compress(input, dir.file("c.sspc"), 2, sigma);
  const DecompressionReport d = decompress(dir.file("c.sspc"), dir.file("out.ply"), 2);
  const std::vector<double> out = sspc::test::read_ply_points(dir.file("out.ply"));
  const double n_in = static_cast<double>(cloud.noisy.size() / 3);
  REQUIRE(out.size() / 3 == d.points_out);
  REQUIRE(c.points_in == cloud.noisy.size() / 3);
  CHECK(c.seeds == d.seeds);
  CHECK(c.params.target_error == sigma);
  CHECK(c.bytes == sspc::test::file_bytes(dir.file("c.sspc")).size());
  // Three doubles a point in, a few bits a point out.
  CHECK(c.bytes * 20 < cloud.noisy.size() * 8);

  const sspc::engine::CloudMetrics m = sspc::engine::compare_clouds(cloud.noisy, out);
  const sspc::engine::CloudMetrics clean = sspc::engine::compare_clouds(cloud.clean, out);
  INFO(tag << ": R " << c.params.radius << ", seeds " << c.seeds << ", bytes " << c.bytes
           << ", points " << n_in << " -> " << d.points_out << ", D2 vs input " << m.d2_rmse
           << ", D2 vs surface " << clean.d2_rmse << ", trimmed Hausdorff " << m.hausdorff_trimmed);
  CHECK(std::abs(static_cast<double>(d.points_out) - n_in) <= 0.1 * n_in);
  CHECK(m.d2_rmse < 1.5 * sigma);
  CHECK(m.hausdorff_trimmed < c.params.radius / 2);
  // The patches average the noise out: nearer the surface than the input.
  CHECK(clean.d2_rmse < sigma);
}

}  // namespace

TEST_CASE("a noisy relief comes back within its noise", "[codec][round_trip]") {
  const double sigma = 0.1;  // a tenth of the sampling step
  check_accuracy(sspc::test::make_relief(256, sigma, 101), sigma, "relief");
}

TEST_CASE("a noisy sphere comes back within its noise", "[codec][round_trip]") {
  // 50000 points on radius 60: spacing ~0.95, R ~9, far below the radius.
  const double sigma = 0.08;
  check_accuracy(sspc::test::make_sphere(50000, 60, {5, -3, 200}, sigma, 102), sigma, "sphere");
}

TEST_CASE("output bytes depend neither on the thread count nor on the run",
          "[codec][round_trip]") {
  sspc::test::ScratchDir dir("determinism");
  const std::string input = dir.file("in.ply");
  sspc::test::write_ply(input, sspc::test::make_relief(160, 0.1, 103).noisy);
  compress(input, dir.file("one.sspc"), 1, 0.1);
  compress(input, dir.file("two.sspc"), 2, 0.1);
  compress(input, dir.file("again.sspc"), 2, 0.1);
  CHECK(same_file_bytes(dir.file("one.sspc"), dir.file("two.sspc")));
  CHECK(same_file_bytes(dir.file("two.sspc"), dir.file("again.sspc")));
  const DecompressionReport d1 = decompress(dir.file("one.sspc"), dir.file("a.ply"), 1);
  const DecompressionReport d2 = decompress(dir.file("one.sspc"), dir.file("b.ply"), 2);
  decompress(dir.file("one.sspc"), dir.file("c.ply"), 2);
  CHECK(d1.points_out == d2.points_out);
  CHECK(same_file_bytes(dir.file("a.ply"), dir.file("b.ply")));
  CHECK(same_file_bytes(dir.file("b.ply"), dir.file("c.ply")));
  // Nothing but the outputs is left in the directory.
  CHECK(dir.entries() == std::vector<std::string>{"a.ply", "again.sspc", "b.ply", "c.ply", "in.ply",
                                                  "one.sspc", "two.sspc"});
}
