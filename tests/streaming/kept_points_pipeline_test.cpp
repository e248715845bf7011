// `--keep-points` through the out-of-core pipeline: exactly the input's
// points come back, each within M of its own position and with its own
// attribute values; tiles decode alone to their share of the full decode;
// the shared LAS files come back record for record at the default bound.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "io/container_reader.hpp"
#include "io/las_format.hpp"
#include "io/point_format.hpp"
#include "io/point_writer.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"
#include "tests/streaming/point_file_fixture.hpp"

namespace {

using sspc::io::PointBlock;
using sspc::io::ScalarType;
using sspc::streaming::CompressOptions;
using sspc::streaming::DecompressOptions;

// A relief with duplicates, a float attribute, a class and a GPS time that
// names each point (unique, so decoded points match input ones one to one).
PointBlock attributed_relief() {
  const sspc::test::NoisyCloud cloud = sspc::test::make_relief(120, 0.05, 77);
  PointBlock b;
  b.xyz = cloud.noisy;
  b.xyz.insert(b.xyz.end(), cloud.noisy.begin(), cloud.noisy.begin() + 300);  // 100 duplicates
  b.set_attribute_fields({sspc::io::make_attribute_field("reflectance", ScalarType::F32),
                          sspc::io::make_attribute_field("classification", ScalarType::U8),
                          sspc::io::make_attribute_field("gps_time", ScalarType::F64)});
  b.attributes.resize(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double* p = &b.xyz[3 * i];
    b.attributes.set(0, i, static_cast<float>(0.3 + 0.01 * std::sin(p[0]) + 1e-4 * static_cast<double>(i % 13)));
    b.attributes.set(1, i, static_cast<double>((i * 7) % 5));
    b.attributes.set(2, i, 4.0e5 + 1e-5 * static_cast<double>(i) + 1e-9 * std::cos(static_cast<double>(i)));
  }
  return b;
}

struct KeptFixture : sspc::test::PointFileFixture {
  KeptFixture() : PointFileFixture("kept-points", attributed_relief()) {}

  sspc::streaming::CompressionReport compress(const std::string& out, std::optional<double> max_error) const {
    CompressOptions o;
    o.inputs = {input};
    o.output = dir.file(out);
    o.temp_dir = dir.file("");
    o.tile_points = 4000;
    o.keep_points = true;
    o.codec.max_error = max_error;
    return sspc::streaming::compress_file(o);
  }
};

}  // namespace

TEST_CASE("kept points: every input point once, within M, with its own values", "[streaming][kept]") {
  const KeptFixture f;
  constexpr double kM = 0.02;
  const auto r = f.compress("k.sspc", kM);
  REQUIRE(r.tiles >= 4);
  CHECK(r.params.kept_points);
  const PointBlock out = f.decode("k.sspc");
  REQUIRE(out.size() == f.points.size());
  std::map<double, std::size_t> by_time;
  for (std::size_t i = 0; i < f.points.size(); ++i) by_time[f.points.attributes.get(2, i)] = i;
  std::vector<bool> seen(f.points.size(), false);
  double farthest = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto it = by_time.find(out.attributes.get(2, i));
    REQUIRE(it != by_time.end());  // GPS time exact
    const std::size_t j = it->second;
    REQUIRE(!seen[j]);
    seen[j] = true;
    CHECK(out.attributes.get(0, i) == f.points.attributes.get(0, j));  // a float, exact
    CHECK(out.attributes.get(1, i) == f.points.attributes.get(1, j));
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += std::pow(out.xyz[3 * i + a] - f.points.xyz[3 * j + a], 2);
    farthest = std::max(farthest, std::sqrt(d2));
  }
  INFO("farthest " << farthest);
  CHECK(farthest <= kM);
}

TEST_CASE("kept points: each tile decodes alone to its share of the full decode", "[streaming][kept]") {
  const KeptFixture f;
  f.compress("k.sspc", 0.05);
  const PointBlock full = f.decode("k.sspc");
  const PointBlock joined = f.decode_tile_by_tile("k.sspc");
  REQUIRE(joined.xyz == full.xyz);
  for (std::size_t a = 0; a < 3; ++a) CHECK(std::ranges::equal(joined.attributes.column(a), full.attributes.column(a)));
}

TEST_CASE("kept points keep their bound over tiles kilometres wide", "[streaming][kept]") {
  // Float offsets from a tile's corner would move a point 13 km away by
  // half a millimetre: the bucket files of kept points hold doubles.
  PointBlock line;
  for (int i = 0; i < 12000; ++i) {
    const double x = 3.3 * i + 0.000123 * (i % 7);
    line.xyz.insert(line.xyz.end(), {x, 0.5 * std::sin(0.01 * i), 100 + 0.001 * (i % 11)});
  }
  sspc::test::PointFileFixture f("kept-wide", line);
  CompressOptions o;
  o.inputs = {f.input};
  o.output = f.dir.file("w.sspc");
  o.temp_dir = f.dir.file("");
  o.tile_points = 4000;
  o.keep_points = true;
  constexpr double kM = 0.0005;
  o.codec.max_error = kM;
  REQUIRE(sspc::streaming::compress_file(o).tiles >= 3);
  const PointBlock out = f.decode("w.sspc");
  REQUIRE(out.size() == line.size());
  // Points come back in their input order here (one sequence per tile), so
  // each is matched by its x.
  std::vector<std::size_t> order(out.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return out.xyz[3 * a] < out.xyz[3 * b]; });
  double farthest = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += std::pow(out.xyz[3 * order[k] + a] - line.xyz[3 * k + a], 2);
    farthest = std::max(farthest, std::sqrt(d2));
  }
  INFO("farthest " << farthest);
  CHECK(farthest <= kM);
}

TEST_CASE("kept points of a file with no coordinate step need a bound", "[streaming][kept]") {
  const KeptFixture f;
  CHECK(sspc::test::code_of([&] { f.compress("none.sspc", std::nullopt); }) == sspc::ErrorCode::InvalidArgument);
  CHECK(!std::filesystem::exists(f.dir.file("none.sspc")));
}

TEST_CASE("kept points give back the shared LAS files' point records", "[streaming][kept][data]") {
  const std::string dir_path = std::string(SSPC_SHARED_DATA) + "/las";
  if (!std::filesystem::exists(dir_path)) {
    WARN("skipped: " << dir_path << " is absent");
    return;
  }
  sspc::test::ScratchDir dir("kept-las");
  for (const char* name : {"autzen_trim.las", "simple.las", "test1_4.las", "extrabytes.las"}) {
    INFO(name);
    CompressOptions o;
    o.inputs = {dir_path + "/" + name};
    o.output = dir.file("k.sspc");
    o.keep_points = true;
    std::filesystem::remove(o.output);
    sspc::streaming::compress_file(o);
    DecompressOptions d;
    d.input = o.output;
    d.output = dir.file("k.las");
    std::filesystem::remove(d.output);
    sspc::streaming::decompress_file(d);
    const auto records = [](const std::string& path) {
      const auto bytes = sspc::test::file_bytes(path);
      const auto h = sspc::io::decode_las_header(bytes, path);
      std::vector<std::vector<std::uint8_t>> out;
      for (std::uint64_t i = 0; i < h.point_count; ++i) {
        const auto at = bytes.begin() + static_cast<std::ptrdiff_t>(h.point_data_offset + i * h.record_length);
        out.emplace_back(at, at + h.record_length);
      }
      std::sort(out.begin(), out.end());
      return out;
    };
    CHECK(records(o.inputs[0]) == records(d.output));
  }
}

namespace {

// 800 points strewn over a square kilometre: far too sparse for surface
// patches, as a thinned airborne file is.
PointBlock strewn_points() {
  PointBlock b;
  std::uint64_t state = 12345;
  const auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 800; ++i) b.xyz.insert(b.xyz.end(), {1000 * next(), 1000 * next(), 50 + 5 * next()});
  return b;
}

std::string joined_notes(const sspc::streaming::CompressionReport& r) {
  std::string all;
  for (const std::string& n : r.notes) all += n + "\n";
  return all;
}

}  // namespace

TEST_CASE("a cloud too sparse for patches is kept, at its format's step when it declares one", "[streaming][kept]") {
  sspc::test::ScratchDir dir("kept-sparse");
  const PointBlock points = strewn_points();
  for (const char* name : {"in.las", "in.ply"}) {
    sspc::io::PointWriterOptions w;
    w.double_precision = true;
    auto writer = sspc::io::open_point_writer(dir.file(name), w);
    writer->write(points);
    writer->commit();
  }
  CompressOptions o;
  o.inputs = {dir.file("in.las")};
  o.output = dir.file("las.sspc");
  const auto r = sspc::streaming::compress_file(o);
  INFO(joined_notes(r));
  REQUIRE(r.params.kept_points);
  CHECK(joined_notes(r).find("too few to learn from") != std::string::npos);
  DecompressOptions d;
  d.input = o.output;
  d.output = dir.file("las.ply");
  sspc::streaming::decompress_file(d);
  const PointBlock out = sspc::io::read_all(*sspc::io::open_point_reader(d.output));
  REQUIRE(out.size() == points.size());
  // Each decoded point is one of the input's, to the LAS file's step.
  const PointBlock stored = sspc::io::read_all(*sspc::io::open_point_reader(dir.file("in.las")));
  std::vector<std::array<double, 3>> a(stored.size()), b(out.size());
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = {stored.xyz[3 * i], stored.xyz[3 * i + 1], stored.xyz[3 * i + 2]};
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = {out.xyz[3 * i], out.xyz[3 * i + 1], out.xyz[3 * i + 2]};
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  double farthest = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k) farthest = std::max(farthest, std::abs(a[i][k] - b[i][k]));
  CHECK(farthest <= r.params.direct_error);

  SECTION("a given error resamples it with patches") {
    o.output = dir.file("error.sspc");
    o.codec.error = 1.0;
    CHECK_FALSE(sspc::streaming::compress_file(o).params.kept_points);
  }
  SECTION("a format with no declared step is kept within the error measured on it") {
    o.inputs = {dir.file("in.ply")};
    o.output = dir.file("ply.sspc");
    const auto p = sspc::streaming::compress_file(o);
    REQUIRE(p.params.kept_points);
    CHECK(joined_notes(p).find("the error measured on it") != std::string::npos);
    d.input = o.output;
    d.output = dir.file("ply.ply");
    sspc::streaming::decompress_file(d);
    CHECK(sspc::io::read_all(*sspc::io::open_point_reader(d.output)).size() == points.size());
  }
}
