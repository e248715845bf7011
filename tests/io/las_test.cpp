// LAS reader against files assembled from the specification's tables, and
// LAS writer -> reader round trips: geographic coordinates exact, header
// fields and coordinate system records given back, errors by code.
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>

#include "io/las_format.hpp"
#include "io/las_reader.hpp"
#include "io/las_writer.hpp"
#include "io/ply_reader.hpp"
#include "io/source_metadata.hpp"
#include "io_test_support.hpp"
#include "las_test_support.hpp"

namespace sspc::io {
namespace {

using test::append_las_point;
using test::las_file;
using test::las_record;
using test::LasSpec;
using test::read_bytes;
using test::require_error;
using test::TempDir;

PointBlock read_las(const std::vector<std::uint8_t>& bytes) {
  return read_all(*open_las_reader_from_bytes(bytes, "test.las"));
}

std::vector<std::uint8_t> bytes_of(const std::string& text) { return {text.begin(), text.end()}; }

LasFrame geo_frame() {
  LasFrame f;
  f.version_minor = 2;
  f.point_format = 3;
  f.file_source_id = 7;
  f.scale = {0.01, 0.01, 0.01};
  f.offset = {636000, 8480000, 0};
  f.system_identifier = "scanner";
  f.generating_software = "survey tool 1.0";
  f.kept_records = {
      {"LASF_Projection", 34735, "GeoKeyDirectoryTag", {1, 0, 1, 0, 3, 0, 0, 0}},
      {"LASF_Projection", 34736, "GeoDoubleParamsTag", std::vector<std::uint8_t>(16, 0x40)},
      {"LASF_Projection", 34737, "GeoAsciiParamsTag", bytes_of("NAD83 / Oregon|")},
      {"LASF_Projection", 2112, "OGC WKT", bytes_of("PROJCS[\"x\"]")}};
  return f;
}

PointBlock geo_points() {
  PointBlock b;
  // Values on the 0.01 grid far from the origin, where floats would round.
  for (int i = 0; i < 100; ++i) {
    b.xyz.push_back(636000 + 1234.56 + 0.01 * i);
    b.xyz.push_back(8480000 + 987.65 - 0.37 * i);
    b.xyz.push_back(-12.34 + 0.05 * i);
  }
  return b;
}

void write_las(const std::string& path, const PointBlock& points, const LasFrame* frame,
               std::optional<std::uint64_t> count = std::nullopt) {
  LasWriter writer(path, {count, frame, {}});
  writer.write(points);
  writer.commit();
}

}  // namespace

TEST_CASE("las reader takes x y z from every point format, skipping extra bytes",
          "[io][las]") {
  for (std::uint8_t format = 0; format <= kLasMaxPointFormat; ++format) {
    for (std::uint16_t extra : {0, 5}) {
      CAPTURE(int(format), extra);
      LasSpec s;
      s.minor = las_min_minor(format);
      s.header_size = las_header_size(s.minor);
      s.point_format = format;
      s.record_length = static_cast<std::uint16_t>(kLasRecordLength[format] + extra);
      s.legacy_count = format < 6 ? 2 : 0;
      s.count = 2;
      s.scale[2] = 0.001;
      s.offset[0] = 1000;
      std::vector<std::uint8_t> points;
      append_las_point(points, s.record_length, 1, -2, 3);
      append_las_point(points, s.record_length, -2147483647 - 1, 2147483647, 0);
      const PointBlock b = read_las(las_file(s, {}, points));
      REQUIRE(b.size() == 2);
      CHECK_FALSE(b.has_normals());
      CHECK(b.xyz[0] == 1 * 0.01 + 1000);
      CHECK(b.xyz[1] == -2 * 0.01);
      CHECK(b.xyz[2] == 3 * 0.001);
      CHECK(b.xyz[3] == -2147483648.0 * 0.01 + 1000);
      CHECK(b.xyz[4] == 2147483647.0 * 0.01);
    }
  }
}

TEST_CASE("las reader honours the offset to point data, VLRs, EVLRs and 1.4 counts",
          "[io][las]") {
  LasSpec s;
  s.minor = 4;
  s.header_size = 375;
  s.point_format = 6;
  s.record_length = 30;
  s.count = 3;  // legacy count left 0, as LAS 1.4 wants for format 6
  std::vector<std::uint8_t> records = las_record("LASF_Projection", 2112, bytes_of("WKT"));
  const auto other = las_record("Other", 7, {1, 2, 3});
  records.insert(records.end(), other.begin(), other.end());
  s.vlr_count = 2;
  s.point_data_offset = static_cast<std::uint32_t>(375 + records.size() + 10);  // padding
  std::vector<std::uint8_t> points;
  for (int i = 0; i < 3; ++i) append_las_point(points, 30, i, 10 * i, 100 * i);
  s.first_evlr = s.point_data_offset + points.size();
  s.evlr_count = 1;
  auto file = las_file(s, records, points);
  const auto evlr = las_record("LASF_Projection", 34737, bytes_of("ascii params"), true);
  file.insert(file.end(), evlr.begin(), evlr.end());

  auto reader = open_las_reader_from_bytes(file, "test.las");
  REQUIRE(reader->point_count() == 3);
  const PointBlock b = read_all(*reader);
  CHECK(b.xyz == std::vector<double>{0, 0, 0, 0.01, 0.1, 1, 0.02, 0.2, 2});
  const SourceMetadata& m = reader->metadata();
  CHECK(m.format == PointFormat::Las);
  REQUIRE(m.las);
  CHECK(m.las->version_minor == 4);
  CHECK(m.las->point_format == 6);
  CHECK(m.las->system_identifier == "test system");
  CHECK(m.las->generating_software == "test software");
  REQUIRE(m.las->kept_records.size() == 2);  // "Other" is not a coordinate system record
  CHECK(m.las->kept_records[0].record_id == 2112);
  CHECK(m.las->kept_records[0].data == bytes_of("WKT"));
  CHECK(m.las->kept_records[0].description == "desc");
  CHECK(m.las->kept_records[1].record_id == 34737);
  CHECK(m.las->kept_records[1].data == bytes_of("ascii params"));
}

TEST_CASE("las writer keeps geographic coordinates exact at scale 0.01", "[io][las]") {
  TempDir dir("las-geo");
  const std::string path = dir.file("geo.las");
  const LasFrame frame = geo_frame();
  const PointBlock points = geo_points();
  write_las(path, points, &frame);
  auto reader = open_las_reader(path);
  const PointBlock back = read_all(*reader);
  REQUIRE(back.size() == points.size());
  for (std::size_t i = 0; i < points.xyz.size(); ++i) {
    const int a = static_cast<int>(i % 3);
    const double q = std::round((points.xyz[i] - frame.offset[a]) / frame.scale[a]);
    REQUIRE(back.xyz[i] == q * frame.scale[a] + frame.offset[a]);
    REQUIRE(std::abs(back.xyz[i] - points.xyz[i]) < 1e-6);
  }
  SECTION("header fields and records come back, so does a second generation") {
    const LasFrame& got = *reader->metadata().las;
    CHECK(got == frame);
    const std::string again = dir.file("again.las");
    write_las(again, back, &got);
    CHECK(read_all(*open_las_reader(again)).xyz == back.xyz);
    CHECK(read_bytes(again) == read_bytes(path));
  }
  SECTION("header bounding box and counts by return are filled at commit") {
    const auto bytes = read_bytes(path);
    const LasHeader h = decode_las_header(bytes, path);
    CHECK(h.point_count == 100);
    CHECK(h.count_by_return[0] == 100);
    CHECK(h.min[0] == back.xyz[0]);
    CHECK(h.max[0] == back.xyz[3 * 99]);
    CHECK(h.max[1] == back.xyz[1]);
    CHECK(h.record_length == 34);
    // Return 1 of 1 in every record, everything else zero.
    const std::size_t first = h.point_data_offset;
    CHECK(bytes[first + kLasReturnByte] == 0x09);
    CHECK(bytes[first + 12] == 0);
    CHECK(bytes[first + 33] == 0);
  }
}

TEST_CASE("las writer: 1.4 with a record over 65535 bytes writes it as an EVLR",
          "[io][las]") {
  TempDir dir("las-evlr");
  LasFrame frame = geo_frame();
  frame.version_minor = 4;
  frame.point_format = 7;
  frame.global_encoding = 0x0017;  // waveform bits are dropped on output
  frame.kept_records[3].data.assign(70000, 'W');
  const std::string path = dir.file("big.las");
  write_las(path, geo_points(), &frame, 100);
  auto reader = open_las_reader(path);
  CHECK(read_all(*reader).size() == 100);
  LasFrame expected = frame;
  expected.global_encoding = 0x0011;
  // The big record is the last one, so VLRs-then-EVLRs keeps the order.
  CHECK(*reader->metadata().las == expected);
  const LasHeader h = decode_las_header(read_bytes(path), path);
  CHECK(h.vlr_count == 3);
  CHECK(h.evlr_count == 1);
  CHECK(h.point_count == 100);
  SECTION("LAS 1.2 cannot hold it") {
    frame.version_minor = 2;
    frame.point_format = 3;
    require_error([&] { LasWriter(dir.file("no.las"), {std::nullopt, &frame, {}}); },
                  ErrorCode::LimitExceeded, "EVLR");
  }
}

TEST_CASE("las writer: versions 1.0 and 1.3, and a version raised to fit the format",
          "[io][las]") {
  TempDir dir("las-versions");
  for (std::uint8_t minor : {0, 3}) {
    LasFrame frame = geo_frame();
    frame.version_minor = minor;
    frame.point_format = 1;
    const std::string path = dir.file("v" + std::to_string(minor) + ".las");
    write_las(path, geo_points(), &frame);
    auto reader = open_las_reader(path);
    CHECK(read_all(*reader).size() == 100);
    CHECK(reader->metadata().las->version_minor == minor);
  }
  LasFrame frame = geo_frame();
  frame.version_minor = 2;
  frame.point_format = 6;
  write_las(dir.file("raised.las"), geo_points(), &frame);
  CHECK(open_las_reader(dir.file("raised.las"))->metadata().las->version_minor == 4);
}

TEST_CASE("las writer without a frame picks LAS 1.2, format 0 and a fine scale",
          "[io][las]") {
  TempDir dir("las-default");
  const std::string path = dir.file("d.las");
  SECTION("a block 37 units across: 0.0001, offset at a round corner") {
    write_las(path, geo_points(), nullptr);
    auto reader = open_las_reader(path);
    const LasFrame& f = *reader->metadata().las;
    CHECK(f.version_minor == 2);
    CHECK(f.point_format == 0);
    CHECK(f.scale[0] == 0.0001);
    CHECK(f.scale[2] == 0.0001);
    CHECK(f.offset[0] == 637200);
    CHECK(f.offset[1] == 8480900);
    CHECK(f.offset[2] == -100);
    const PointBlock back = read_all(*reader);
    for (std::size_t i = 0; i < back.xyz.size(); ++i) {
      REQUIRE(std::abs(back.xyz[i] - geo_points().xyz[i]) <= 0.00005 + 1e-9);
    }
  }
  SECTION("a kilometre across: millimetres") {
    PointBlock b;
    b.xyz = {636000.1234, 8480000, 0, 637000, 8480500, 100};
    write_las(path, b, nullptr);
    const auto reader = open_las_reader(path);  // the frame lives as long as the reader
    const LasFrame& f = *reader->metadata().las;
    CHECK(f.scale == std::array<double, 3>{0.001, 0.001, 0.001});
    CHECK(f.offset == std::array<double, 3>{636000, 8480000, 0});
  }
  SECTION("an object a few centimetres across gets a scale below a micrometre") {
    PointBlock b;
    b.xyz = {0.01, 0.02, 0.03, 0.05, -0.02, 0.0, 0.0123456, 0.0, 0.01};
    write_las(path, b, nullptr);
    auto reader = open_las_reader(path);
    CHECK(reader->metadata().las->scale[0] == 1e-7);
    const PointBlock back = read_all(*reader);
    for (std::size_t i = 0; i < b.xyz.size(); ++i) {
      REQUIRE(std::abs(back.xyz[i] - b.xyz[i]) <= 0.5e-7 + 1e-15);
    }
  }
  SECTION("a point far outside int32 steps is refused and nothing is left") {
    PointBlock b;
    b.xyz = {0, 0, 0, 1, 1, 1};
    {
      LasWriter writer(path);
      writer.write(b);
      PointBlock far;
      far.xyz = {1e9, 0, 0};
      require_error([&] { writer.write(far); }, ErrorCode::LimitExceeded, "does not fit a LAS int32");
      PointBlock nan;
      nan.xyz = {std::nan(""), 0, 0};
      require_error([&] { writer.write(nan); }, ErrorCode::InvalidArgument, "non-finite");
    }
    CHECK(dir.entries().empty());
  }
  SECTION("no points") {
    LasWriter writer(path);
    writer.commit();
    CHECK(open_las_reader(path)->point_count() == 0);
  }
}

TEST_CASE("las reader errors name the file and the byte offset", "[io][las][errors]") {
  LasSpec s;
  std::vector<std::uint8_t> points;
  append_las_point(points, 20, 1, 2, 3);
  s.legacy_count = 1;
  const auto good = las_file(s, {}, points);
  REQUIRE(read_las(good).size() == 1);
  const auto fails = [](std::vector<std::uint8_t> bytes, ErrorCode code, const char* fragment) {
    require_error([&] { read_las(bytes); }, code, fragment);
    require_error([&] { read_las(bytes); }, code, "test.las: ");
  };
  SECTION("a few bytes of LAS") { fails(bytes_of("LASF short"), ErrorCode::Truncated, "byte offset"); }
  SECTION("one byte changed") {
    struct Patch {
      std::size_t offset;
      std::uint8_t value;
      ErrorCode code;
      const char* fragment;
    };
    const Patch patches[] = {
        {3, 'X', ErrorCode::Corrupted, "not a LAS file"},
        {107, 2, ErrorCode::Truncated, "declares 2 points"},
        {24, 2, ErrorCode::VersionUnsupported, "LAS version 2.2"},
        {25, 5, ErrorCode::VersionUnsupported, "1.5"},
        {104, 11, ErrorCode::Corrupted, "point data format 11"},
        {104, 1, ErrorCode::Corrupted, "shorter than the 28 bytes"},
        {104, 0x83, ErrorCode::Corrupted, "shorter than the 34 bytes of point format 3"},
    };
    for (const Patch& p : patches) {
      CAPTURE(p.offset, int(p.value));
      auto b = good;
      b[p.offset] = p.value;
      fails(b, p.code, p.fragment);
    }
  }
  SECTION("header cut short") {
    fails(std::vector<std::uint8_t>(good.begin(), good.begin() + 150), ErrorCode::Truncated, "byte offset");
  }
  SECTION("a huge declared count is refused before any allocation") {
    auto b = good;
    test::put_le_at<std::uint32_t>(b, 107, 0xFFFFFFFFu);
    fails(b, ErrorCode::Truncated, "declares 4294967295 points");
  }
  SECTION("zero scale") {
    auto b = good;
    test::put_le_at<double>(b, 131, 0.0);
    fails(b, ErrorCode::Corrupted, "scale");
  }
  SECTION("offset to point data inside the header") {
    auto b = good;
    test::put_le_at<std::uint32_t>(b, 96, 100);
    fails(b, ErrorCode::Corrupted, "offset to point data 100");
  }
  SECTION("VLR count that cannot fit") {
    auto b = good;
    test::put_le_at<std::uint32_t>(b, 100, 1000000);
    fails(b, ErrorCode::Corrupted, "VLRs cannot fit");
  }
  SECTION("VLR running into the point data") {
    LasSpec v = s;
    v.vlr_count = 1;
    auto record = las_record("LASF_Projection", 2112, bytes_of("WKT"));
    test::put_le_at<std::uint16_t>(record, 20, 500);
    fails(las_file(v, record, points), ErrorCode::Corrupted, "runs past the start of the point data");
  }
}

TEST_CASE("las reader: EVLR errors", "[io][las][errors]") {
  LasSpec s;
  s.minor = 4;
  s.header_size = 375;
  s.count = 1;
  s.legacy_count = 1;
  std::vector<std::uint8_t> points;
  append_las_point(points, 20, 1, 2, 3);
  s.evlr_count = 1;
  SECTION("EVLR inside the point data") {
    s.first_evlr = 380;
    require_error([&] { read_las(las_file(s, {}, points)); }, ErrorCode::Corrupted, "first EVLR");
  }
  SECTION("EVLR past the end") {
    s.first_evlr = 375 + 20;
    auto file = las_file(s, {}, points);
    auto evlr = las_record("LASF_Projection", 2112, bytes_of("WKT"), true);
    test::put_le_at<std::uint64_t>(evlr, 20, 1ull << 40);
    file.insert(file.end(), evlr.begin(), evlr.end());
    require_error([&] { read_las(file); }, ErrorCode::Truncated, "runs past the end");
  }
}

TEST_CASE("las reader: a file ending inside the points fails on read, naming the offset",
          "[io][las][errors]") {
  TempDir dir("las-truncated");
  const std::string path = dir.file("t.las");
  write_las(path, geo_points(), nullptr);
  auto bytes = read_bytes(path);
  // Keep the header's count but cut the last record: the open check sees a
  // count that does not fit.
  bytes.resize(bytes.size() - 1);
  require_error([&] { read_las(bytes); }, ErrorCode::Truncated, "the file holds 99");
}

TEST_CASE("autzen written as LAS with its offset reads back exactly", "[io][las][data]") {
  const std::string source = std::string(SSPC_SHARED_DATA) + "/autzen.ply";
  if (!std::filesystem::exists(source)) {
    WARN("skipped: " << source << " is absent");
    return;
  }
  const PointBlock ply = read_all(*open_ply_reader(source));
  REQUIRE(ply.size() == 110000);
  // The PLY holds float(X * 0.01 - (636000, 848000, 0)); put the offset back.
  const std::array<double, 3> shift{636000, 848000, 0};
  PointBlock geo;
  for (std::size_t i = 0; i < ply.xyz.size(); ++i) geo.xyz.push_back(ply.xyz[i] + shift[i % 3]);
  LasFrame frame;
  frame.point_format = 3;
  frame.scale = {0.01, 0.01, 0.01};
  frame.offset = shift;
  TempDir dir("las-autzen");
  const std::string path = dir.file("autzen.las");
  write_las(path, geo, &frame, geo.size());
  const PointBlock back = read_all(*open_las_reader(path));
  REQUIRE(back.size() == ply.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < back.xyz.size(); ++i) {
    const float original = static_cast<float>(ply.xyz[i]);
    if (static_cast<float>(back.xyz[i] - shift[i % 3]) != original) ++differing;
  }
  CHECK(differing == 0);
}

}  // namespace sspc::io
