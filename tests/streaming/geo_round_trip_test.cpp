// A geo-referenced LAS through compress and decompress: coordinates in the
// millions keep their precision (doubles inside, seeds quantized from a
// stored origin), and the decoded LAS comes back in the input's frame, with
// its scale, offset and coordinate-system records.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/metrics/cloud_metrics.hpp"
#include "io/point_format.hpp"
#include "io/point_writer.hpp"
#include "io/source_metadata.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

constexpr double kEast = 636000.0, kNorth = 8480000.0;

// A LAS source frame: LAS 1.<minor>, one scale on every axis, and a WKT
// coordinate-system record.
sspc::io::SourceMetadata las_frame(std::uint8_t minor, std::uint8_t point_format, double scale,
                                   const std::array<double, 3>& offset, const std::string& system,
                                   const std::string& wkt) {
  sspc::io::LasFrame las;
  las.version_minor = minor;
  las.point_format = point_format;
  las.scale = {scale, scale, scale};
  las.offset = offset;
  las.system_identifier = system;
  std::vector<std::uint8_t> data(wkt.begin(), wkt.end());
  data.push_back(0);
  las.kept_records.push_back({"LASF_Projection", 2112, "OGC WKT", data});
  sspc::io::SourceMetadata m;
  m.format = sspc::io::PointFormat::Las;
  m.las = las;
  return m;
}

sspc::io::SourceMetadata utm_frame() { return las_frame(2, 1, 0.001, {kEast, kNorth, 0}, "survey", "PROJCS"); }

void write_las(const std::string& path, const std::vector<double>& xyz, const sspc::io::SourceMetadata& frame) {
  sspc::io::PointWriterOptions o;
  o.metadata = &frame;
  o.point_count = xyz.size() / 3;
  auto writer = sspc::io::open_point_writer(path, o);
  sspc::io::PointBlock block;
  block.xyz = xyz;
  writer->write(block);
  writer->commit();
}

}  // namespace

TEST_CASE("a geo-referenced LAS comes back in its own frame and accuracy", "[streaming][geo]") {
  sspc::test::ScratchDir dir("geo");
  // A relief in metres (spacing 1, noise 0.1) moved to UTM-like coordinates.
  sspc::test::NoisyCloud cloud = sspc::test::make_relief(160, 0.1, 55);
  for (std::size_t i = 0; i < cloud.noisy.size(); i += 3) {
    cloud.noisy[i] += kEast;
    cloud.noisy[i + 1] += kNorth;
  }
  const sspc::io::SourceMetadata frame = utm_frame();
  write_las(dir.file("in.las"), cloud.noisy, frame);
  const std::vector<double> input = sspc::io::read_all(*sspc::io::open_point_reader(dir.file("in.las"))).xyz;

  sspc::streaming::CompressOptions c;
  c.inputs = {dir.file("in.las")};
  c.output = dir.file("geo.sspc");
  c.codec.error = 0.1;
  c.tile_points = 8000;
  REQUIRE(sspc::streaming::compress_file(c).tiles > 1);
  sspc::streaming::DecompressOptions d;
  d.input = c.output;
  d.output = dir.file("out.las");
  sspc::streaming::decompress_file(d);

  const auto reader = sspc::io::open_point_reader(dir.file("out.las"));
  REQUIRE(reader->metadata().las.has_value());
  const sspc::io::LasFrame& back = *reader->metadata().las;
  CHECK(back.scale == frame.las->scale);
  CHECK(back.offset == frame.las->offset);
  CHECK(back.point_format == frame.las->point_format);
  CHECK(back.system_identifier == frame.las->system_identifier);
  CHECK(back.kept_records == frame.las->kept_records);
  const std::vector<double> output = sspc::io::read_all(*reader).xyz;
  const auto m = sspc::engine::compare_clouds(input, output);
  INFO("D2 " << m.d2_rmse << ", points " << m.points_ref << " -> " << m.points_test);
  // The same bound as the relief round trip in local coordinates: no
  // precision lost to the millions.
  CHECK(m.d2_rmse < 1.5 * 0.1);
  CHECK(std::abs(double(m.points_test) - double(m.points_ref)) < 0.1 * m.points_ref);
}

namespace {

// autzen.ply holds float(X * 0.01) minus this round offset (its README).
constexpr double kAutzenEast = 636000.0, kAutzenNorth = 848000.0;

sspc::io::SourceMetadata autzen_frame() {
  sspc::io::SourceMetadata m = las_frame(
      4, 6, 0.01, {kAutzenEast, kAutzenNorth, 0}, "airborne",
      "PROJCS[\"NAD83(HARN) / Oregon GIC Lambert (ft)\",GEOGCS[\"NAD83(HARN)\"],"
      "PROJECTION[\"Lambert_Conformal_Conic_2SP\"],UNIT[\"foot\",0.3048]]");
  m.las->global_encoding = 0x0011;  // adjusted GPS time, coordinate system as WKT
  return m;
}

// Compresses `input` with the defaults, decodes it to the same format
// ("d2-out.<ext>" in `dir`) and returns the D2 error against the input.
double default_d2(const std::string& input, const sspc::test::ScratchDir& dir,
                  std::vector<double>* decoded = nullptr) {
  sspc::streaming::CompressOptions c;
  c.inputs = {input};
  c.output = dir.file("d2.sspc");
  std::filesystem::remove(c.output);
  sspc::streaming::compress_file(c);
  sspc::streaming::DecompressOptions d;
  d.input = c.output;
  d.output = dir.file("d2-out" + std::filesystem::path(input).extension().string());
  std::filesystem::remove(d.output);
  sspc::streaming::decompress_file(d);
  std::vector<double> out = sspc::io::read_all(*sspc::io::open_point_reader(d.output)).xyz;
  const std::vector<double> in = sspc::io::read_all(*sspc::io::open_point_reader(input)).xyz;
  const double d2 = sspc::engine::compare_clouds(in, out).d2_rmse;
  if (decoded) *decoded = std::move(out);
  return d2;
}

}  // namespace

TEST_CASE("autzen as LAS 1.4 in its state-plane frame comes back with its header and accuracy",
          "[streaming][geo][data]") {
  const std::string source = std::string(SSPC_SHARED_DATA) + "/autzen.ply";
  if (!std::filesystem::exists(source)) {
    WARN("skipped: " << source << " is absent");
    return;
  }
  sspc::test::ScratchDir dir("geo-autzen");
  std::vector<double> xyz = sspc::io::read_all(*sspc::io::open_point_reader(source)).xyz;
  REQUIRE(xyz.size() == 3 * 110000);
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    xyz[i] += kAutzenEast;
    xyz[i + 1] += kAutzenNorth;
  }
  const sspc::io::SourceMetadata frame = autzen_frame();
  write_las(dir.file("autzen.las"), xyz, frame);

  std::vector<double> decoded;
  const double d2_las = default_d2(dir.file("autzen.las"), dir, &decoded);
  const auto reader = sspc::io::open_point_reader(dir.file("d2-out.las"));
  REQUIRE(reader->metadata().las.has_value());
  const sspc::io::LasFrame& back = *reader->metadata().las;
  CHECK(int(back.version_minor) == 4);
  CHECK(int(back.point_format) == 6);
  CHECK(back.global_encoding == frame.las->global_encoding);
  CHECK(back.scale == frame.las->scale);
  CHECK(back.offset == frame.las->offset);
  CHECK(back.system_identifier == frame.las->system_identifier);
  CHECK(back.kept_records == frame.las->kept_records);
  // The decoded points sit in the state-plane frame, on the 0.01 ft grid.
  double off_grid = 0;
  for (double v : decoded) off_grid = std::max(off_grid, std::abs(v * 100 - std::round(v * 100)));
  CHECK(off_grid < 1e-3);
  const double d2_ply = default_d2(source, dir);
  INFO("D2 " << d2_las << " ft as LAS in the state-plane frame, " << d2_ply << " ft for autzen.ply");
  // The default on autzen.ply gives 1.16 ft (docs/results.md); millions in
  // the coordinates and a 0.01 ft grid must not cost more than a few %.
  CHECK(d2_las <= 1.05 * d2_ply);
  CHECK(d2_las <= 1.3);
}
