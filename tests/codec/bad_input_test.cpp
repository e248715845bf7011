// Unusable inputs through compress_file: each one throws sspc::Error with a
// pinned code, or yields a small container that decompresses. After an
// error nothing is left beside the input, not even a temporary file.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "io/container_reader.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::ErrorCode;

std::string binary_header(std::size_t vertices) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

std::string float_records(const std::vector<float>& xyz) {
  return std::string(reinterpret_cast<const char*>(xyz.data()), xyz.size() * sizeof(float));
}

struct Outcome {
  bool threw = false;
  ErrorCode code = ErrorCode::Internal;
  std::string message;
  std::vector<std::string> entries;  // of the directory afterwards
};

// Compresses dir/in.ply to dir/out.sspc and records what happened.
Outcome compress_in(const sspc::test::ScratchDir& dir, std::optional<double> radius = {}) {
  sspc::streaming::CompressOptions o;
  o.inputs = {dir.file("in.ply")};
  o.output = dir.file("out.sspc");
  o.threads = 1;
  o.codec.radius = radius;
  Outcome out;
  try {
    sspc::streaming::compress_file(o);
  } catch (const sspc::Error& e) {
    out.threw = true;
    out.code = e.code();
    out.message = e.what();
  }
  out.entries = dir.entries();
  return out;
}

void require_error(const Outcome& o, ErrorCode code) {
  INFO("message: " << o.message);
  REQUIRE(o.threw);
  CHECK(o.code == code);
  CHECK(o.entries == std::vector<std::string>{"in.ply"});
}

bool names_input(const Outcome& o) { return o.message.find("in.ply") != std::string::npos; }

// The container is valid and decodes to a (possibly empty) cloud.
std::uint64_t decoded_points(const sspc::test::ScratchDir& dir) {
  sspc::streaming::DecompressOptions d;
  d.input = dir.file("out.sspc");
  d.output = dir.file("out.ply");
  d.threads = 1;
  const auto report = sspc::streaming::decompress_file(d);
  CHECK(sspc::test::read_ply_points(d.output).size() / 3 == report.points_out);
  return report.points_out;
}

}  // namespace

TEST_CASE("a missing input file is an Io error", "[codec][bad_input]") {
  sspc::test::ScratchDir dir("missing");
  const Outcome o = compress_in(dir);
  REQUIRE(o.threw);
  CHECK(o.code == ErrorCode::Io);
  CHECK(o.entries.empty());
}

TEST_CASE("an empty file is corrupted", "[codec][bad_input]") {
  sspc::test::ScratchDir dir("empty");
  sspc::test::write_file(dir.file("in.ply"), "");
  const Outcome o = compress_in(dir);
  require_error(o, ErrorCode::Corrupted);
  CHECK(names_input(o));
}

TEST_CASE("a file that is not PLY is corrupted", "[codec][bad_input]") {
  sspc::test::ScratchDir dir("not-ply");
  sspc::test::write_file(dir.file("in.ply"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const Outcome o = compress_in(dir);
  require_error(o, ErrorCode::Corrupted);
  CHECK(names_input(o));
}

TEST_CASE("a PLY header without end_header is corrupted", "[codec][bad_input]") {
  sspc::test::ScratchDir dir("bad-header");
  sspc::test::write_file(dir.file("in.ply"), "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                                              "property float x\nproperty float y\n");
  const Outcome o = compress_in(dir);
  require_error(o, ErrorCode::Corrupted);
  CHECK(names_input(o));
}

TEST_CASE("a PLY cut inside its vertex records is truncated", "[codec][bad_input]") {
  sspc::test::ScratchDir dir("truncated");
  std::vector<float> xyz;
  for (int i = 0; i < 500; ++i) xyz.insert(xyz.end(), {float(i % 25), float(i / 25), 0.0f});
  sspc::test::write_file(dir.file("in.ply"), binary_header(1000) + float_records(xyz));
  const Outcome o = compress_in(dir);
  require_error(o, ErrorCode::Truncated);
  CHECK(names_input(o));
}

TEST_CASE("a PLY whose points are all NaN has no usable points", "[codec][bad_input]") {
  sspc::test::ScratchDir dir("nan");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> xyz(3 * 200, nan);
  sspc::test::write_file(dir.file("in.ply"), binary_header(200) + float_records(xyz));
  require_error(compress_in(dir), ErrorCode::InvalidArgument);
}

TEST_CASE("a PLY with no vertices has no usable points", "[codec][bad_input]") {
  sspc::test::ScratchDir dir("zero");
  sspc::test::write_file(dir.file("in.ply"), binary_header(0));
  require_error(compress_in(dir), ErrorCode::InvalidArgument);
}

TEST_CASE("one point has no measurable spacing", "[codec][bad_input]") {
  sspc::test::ScratchDir dir("one");
  sspc::test::write_ply(dir.file("in.ply"), {1.0, 2.0, 3.0});
  require_error(compress_in(dir), ErrorCode::InvalidArgument);
}

TEST_CASE("identical points have no measurable spacing", "[codec][bad_input]") {
  sspc::test::ScratchDir dir("identical");
  std::vector<double> xyz;
  for (int i = 0; i < 1000; ++i) xyz.insert(xyz.end(), {0.5, -0.25, 7.0});
  sspc::test::write_ply(dir.file("in.ply"), xyz);
  require_error(compress_in(dir), ErrorCode::InvalidArgument);
}

TEST_CASE("fewer points than min_neighbors are kept, without seeds",
          "[codec][bad_input]") {
  sspc::test::ScratchDir dir("few");
  // 10 points of a plane: spacing is measurable, but no R-ball holds the
  // 16 neighbours a seed needs, so no patch fits; the cloud is then kept,
  // every point once within the error measured on it.
  std::vector<double> xyz;
  for (int i = 0; i < 10; ++i) xyz.insert(xyz.end(), {0.1 * (i % 4), 0.1 * (i / 4), 0.0});
  sspc::test::write_ply(dir.file("in.ply"), xyz);
  const Outcome o = compress_in(dir);
  INFO("message: " << o.message);
  REQUIRE_FALSE(o.threw);
  CHECK(o.entries == std::vector<std::string>{"in.ply", "out.sspc"});
  const auto reader = sspc::io::ContainerReader::open_file(dir.file("out.sspc"));
  CHECK(reader.header().input_point_count == 10);
  CHECK(reader.tile(0).seed_count == 0);
  CHECK(reader.tile(0).direct_count == 10);
  CHECK(decoded_points(dir) == 10);
}

TEST_CASE("all-NaN input with a given radius gives a container without points",
          "[codec][bad_input]") {
  sspc::test::ScratchDir dir("nan-radius");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> xyz(3 * 200, nan);
  sspc::test::write_file(dir.file("in.ply"), binary_header(200) + float_records(xyz));
  const Outcome o = compress_in(dir, 0.5);
  INFO("message: " << o.message);
  REQUIRE_FALSE(o.threw);
  CHECK(decoded_points(dir) == 0);
}

// docs/format.md: the header's input point count is taken before any
// filtering, so dropped NaN points still count.
TEST_CASE("the container counts the input points before filtering",
          "[codec][bad_input]") {
  sspc::test::ScratchDir dir("nan-count");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> xyz;
  for (int i = 0; i < 400; ++i) xyz.insert(xyz.end(), {float(i % 20), float(i / 20), 0.0f});
  for (int i = 0; i < 100; ++i) xyz.insert(xyz.end(), {nan, 1.0f, 2.0f});
  sspc::test::write_file(dir.file("in.ply"), binary_header(500) + float_records(xyz));
  const Outcome o = compress_in(dir);
  INFO("message: " << o.message);
  REQUIRE_FALSE(o.threw);
  const auto reader = sspc::io::ContainerReader::open_file(dir.file("out.sspc"));
  CHECK(reader.header().input_point_count == 500);
}

TEST_CASE("one point with a given radius gives a container without points",
          "[codec][bad_input]") {
  sspc::test::ScratchDir dir("one-radius");
  sspc::test::write_ply(dir.file("in.ply"), {1.0, 2.0, 3.0});
  const Outcome o = compress_in(dir, 0.5);
  INFO("message: " << o.message);
  REQUIRE_FALSE(o.threw);
  CHECK(decoded_points(dir) == 0);
}

// The radius is derived in the engine, which knows no files; the message
// must still name the input.
TEST_CASE("errors about unusable clouds name the input file", "[codec][bad_input]") {
  sspc::test::ScratchDir dir("naming");
  sspc::test::write_ply(dir.file("in.ply"), {1.0, 2.0, 3.0});
  const Outcome one = compress_in(dir);
  INFO("message: " << one.message);
  CHECK(one.threw);
  CHECK(names_input(one));
  const std::vector<float> nan(3 * 50, std::numeric_limits<float>::quiet_NaN());
  sspc::test::write_file(dir.file("in.ply"), binary_header(50) + float_records(nan));
  const Outcome all_nan = compress_in(dir);
  INFO("message: " << all_nan.message);
  CHECK(all_nan.threw);
  CHECK(names_input(all_nan));
}
