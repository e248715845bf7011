// Attributes through the out-of-core pipeline: a cloud with continuous and
// categorical attributes cut into tiles, compressed and decoded. Every
// categorical value given back is one an input point near it holds; each
// tile decodes alone to the attributes of the full decode; the bytes do
// not depend on the thread count; and a decode without attributes reads no
// attribute bytes (it succeeds where they are damaged).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/attributes/attribute_transfer.hpp"
#include "engine/geometry/kd_tree.hpp"
#include "io/container_reader.hpp"
#include "io/point_format.hpp"
#include "io/point_writer.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"
#include "tests/streaming/point_file_fixture.hpp"

namespace {

using sspc::io::AttributeField;
using sspc::io::PointBlock;
using sspc::io::ScalarType;
using sspc::streaming::CompressionReport;
using sspc::streaming::CompressOptions;
using sspc::streaming::DecompressOptions;

constexpr double kSigma = 0.1;

std::vector<AttributeField> test_fields() {
  return {sspc::io::make_attribute_field("intensity", ScalarType::U16),
          sspc::io::make_attribute_field("classification", ScalarType::U8),
          sspc::io::make_attribute_field("gps_time", ScalarType::F64)};
}

// A relief whose intensity follows the height, whose class is the side of
// a curve it lies on, and whose GPS time grows along x as a sweep's would.
PointBlock attributed_relief() {
  const sspc::test::NoisyCloud cloud = sspc::test::make_relief(160, kSigma, 404);
  PointBlock b;
  b.xyz = cloud.noisy;
  b.set_attribute_fields(test_fields());
  b.attributes.resize(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double* p = &b.xyz[3 * i];
    b.attributes.set(0, i, std::clamp(1000 + 40 * p[2] + 3 * std::sin(0.7 * p[0]), 0.0, 65535.0));
    b.attributes.set(1, i, p[1] > 80 + 20 * std::sin(p[0] / 15) ? 6 : 2);
    b.attributes.set(2, i, 331000000.0 + 0.01 * p[0] + 1e-5 * p[1]);
  }
  return b;
}

struct AttributeFixture : sspc::test::PointFileFixture {
  std::string temp = dir.file("tmp");

  AttributeFixture() : PointFileFixture("attribute-pipeline", attributed_relief()) {
    std::filesystem::create_directory(temp);
  }

  CompressionReport compress(const std::string& out, int threads = 2) const {
    CompressOptions o;
    o.inputs = {input};
    o.output = dir.file(out);
    o.temp_dir = temp;
    o.threads = threads;
    o.tile_points = 6000;
    o.codec.error = kSigma;
    return sspc::streaming::compress_file(o);
  }
};

}  // namespace

TEST_CASE("attributes: categorical values come from input points near them, tiles decode alone",
          "[streaming][attributes]") {
  const AttributeFixture f;
  const CompressionReport r = f.compress("a.sspc");
  REQUIRE(r.tiles >= 4);
  REQUIRE(r.attributes.size() == 3);
  const PointBlock full = f.decode("a.sspc");
  REQUIRE(full.attributes.fields() == test_fields());
  REQUIRE(full.size() > f.points.size() / 2);

  // Each decoded class is the class of an input point within 2 R.
  const sspc::engine::PointKdTree tree(f.points.xyz);
  std::size_t invented = 0;
  std::vector<std::pair<std::uint32_t, double>> near;
  for (std::size_t i = 0; i < full.size(); ++i) {
    tree.radius_search(&full.xyz[3 * i], 2 * r.params.radius, near);
    const double c = full.attributes.get(1, i);
    const bool found =
        std::any_of(near.begin(), near.end(), [&](const auto& k) { return f.points.attributes.get(1, k.first) == c; });
    if (!found) ++invented;
  }
  CHECK(invented == 0);
  // Intensity and GPS time within 1 dB of the transfer ceiling: what the
  // decoded points reach when each holds its nearest input point's value.
  const sspc::engine::AttributeTransfer transfer(full.xyz, f.points.xyz);
  for (std::size_t a : {std::size_t{0}, std::size_t{2}}) {
    std::vector<double> input(f.points.size()), decoded(full.size());
    for (std::size_t i = 0; i < input.size(); ++i) input[i] = f.points.attributes.get(a, i);
    for (std::size_t i = 0; i < decoded.size(); ++i) decoded[i] = full.attributes.get(a, i);
    const double achieved = transfer.measure(decoded, input).mse();
    const double ceiling = transfer.measure(transfer.categorical(input), input).mse();
    INFO(test_fields()[a].name << ": MSE " << achieved << ", ceiling " << ceiling);
    CHECK(achieved <= 1.26 * ceiling);
  }

  const PointBlock joined = f.decode_tile_by_tile("a.sspc");
  REQUIRE(joined.xyz == full.xyz);
  for (std::size_t a = 0; a < 3; ++a) CHECK(std::ranges::equal(joined.attributes.column(a), full.attributes.column(a)));
}

TEST_CASE("attributes: the bytes do not depend on the thread count", "[streaming][attributes]") {
  const AttributeFixture f;
  f.compress("one.sspc", 1);
  f.compress("two.sspc", 2);
  CHECK(sspc::test::same_file_bytes(f.dir.file("one.sspc"), f.dir.file("two.sspc")));
}

TEST_CASE("attributes: a decode without them reads none of their bytes", "[streaming][attributes]") {
  const AttributeFixture f;
  f.compress("a.sspc");
  const PointBlock with = f.decode("a.sspc");
  // Damage the last byte of tile 0's attribute section (just before its checksum).
  const auto reader = sspc::io::ContainerReader::open_file(f.dir.file("a.sspc"));
  const auto& t = reader.tile(0);
  auto bytes = sspc::test::file_bytes(f.dir.file("a.sspc"));
  bytes[t.offset + t.size - 9] ^= 0x5A;
  sspc::test::write_file(f.dir.file("b.sspc"), std::string(bytes.begin(), bytes.end()));
  DecompressOptions none;
  none.attributes = std::vector<std::string>{};
  const PointBlock without = f.decode("b.sspc", none);
  CHECK(!without.attributes.has_fields());
  CHECK(without.xyz == with.xyz);
  CHECK(sspc::test::code_of([&] { f.decode("b.sspc"); }) == sspc::ErrorCode::ChecksumMismatch);
  DecompressOptions intensity;
  intensity.attributes = std::vector<std::string>{"intensity"};
  const PointBlock one = f.decode("a.sspc", intensity);
  REQUIRE(one.attributes.field_count() == 1);
  CHECK(std::ranges::equal(one.attributes.column(0), with.attributes.column(0)));
}
