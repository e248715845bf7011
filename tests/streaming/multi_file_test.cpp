// Several files as one scene: a relief split into four LAS files by x
// quarters compresses as the single file does (the same tiles, payloads
// and D2: only the source list differs), and to the same bytes in any order, as a directory and as an @list; files
// that disagree (coordinate system, attributes, normals) are refused; LAS
// frames of different scales keep the finest; the container lists the
// sources.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/metrics/cloud_metrics.hpp"
#include "io/container_reader.hpp"
#include "io/multi_file_reader.hpp"
#include "io/point_format.hpp"
#include "io/point_writer.hpp"
#include "io/source_metadata.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"
#include "tests/streaming/point_file_fixture.hpp"

namespace {

using sspc::ErrorCode;
using sspc::io::SourceMetadata;
using sspc::test::code_of;

SourceMetadata las_frame(double scale, const std::array<double, 3>& offset, const std::string& wkt) {
  sspc::io::LasFrame las;
  las.version_minor = 2;
  las.point_format = 0;
  las.scale = {scale, scale, scale};
  las.offset = offset;
  std::vector<std::uint8_t> data(wkt.begin(), wkt.end());
  data.push_back(0);
  las.kept_records.push_back({"LASF_Projection", 2112, "OGC WKT", data});
  SourceMetadata m;
  m.format = sspc::io::PointFormat::Las;
  m.las = las;
  return m;
}

const SourceMetadata kFrame = las_frame(0.001, {0, 0, 0}, "PROJCS[\"local\"]");

void write_points(const std::string& path, const std::vector<double>& xyz, const SourceMetadata* frame,
                  bool normals = false) {
  sspc::io::PointWriterOptions o;
  o.metadata = frame;
  o.point_count = xyz.size() / 3;
  o.write_normals = normals;
  auto writer = sspc::io::open_point_writer(path, o);
  sspc::io::PointBlock block;
  block.xyz = xyz;
  if (normals) block.normals.assign(xyz.size(), 0.0f);
  writer->write(block);
  writer->commit();
}

// The relief (spacing 1, noise 0.1) and its four x quarters, as LAS.
struct SplitScene {
  sspc::test::ScratchDir dir{"multi"};
  std::vector<double> whole;
  std::vector<std::string> quarters;  // a, b, c, d from west to east

  SplitScene() {
    whole = sspc::test::make_relief(200, 0.1, 91).noisy;
    write_points(dir.file("whole.las"), whole, &kFrame);
    std::filesystem::create_directories(dir.file("tiles"));
    std::array<std::vector<double>, 4> parts;
    for (std::size_t i = 0; i < whole.size(); i += 3) {
      const int q = std::clamp(static_cast<int>(whole[i] / 50), 0, 3);
      parts[q].insert(parts[q].end(), &whole[i], &whole[i] + 3);
    }
    for (int q = 0; q < 4; ++q) {
      quarters.push_back(dir.file(std::string("tiles/") + char('a' + q) + ".las"));
      write_points(quarters.back(), parts[q], &kFrame);
    }
  }

  sspc::streaming::CompressionReport compress(const std::vector<std::string>& inputs, const std::string& out) const {
    sspc::streaming::CompressOptions o;
    o.inputs = inputs;
    o.output = dir.file(out);
    o.tile_points = 12000;
    o.codec.error = 0.1;
    o.threads = 2;
    return sspc::streaming::compress_file(o);
  }

  double d2(const std::string& packed) const {
    sspc::streaming::DecompressOptions d;
    d.input = dir.file(packed);
    d.output = dir.file(packed + ".ply");
    sspc::streaming::decompress_file(d);
    const std::vector<double> in = sspc::io::read_all(*sspc::io::open_point_reader(dir.file("whole.las"))).xyz;
    return sspc::engine::compare_clouds(in, sspc::test::read_ply_points(d.output)).d2_rmse;
  }
};

std::vector<sspc::io::TileIndexEntry> tiles_of(const std::string& path) {
  const auto reader = sspc::io::ContainerReader::open_file(path);
  std::vector<sspc::io::TileIndexEntry> tiles;
  for (std::size_t t = 0; t < reader.tile_count(); ++t) tiles.push_back(reader.tile(t));
  return tiles;
}

}  // namespace

TEST_CASE("four x quarters compress as the whole file, in any order", "[streaming][multi]") {
  const SplitScene s;
  const auto one = s.compress({s.dir.file("whole.las")}, "one.sspc");
  const auto& q = s.quarters;
  const auto four = s.compress({q[0], q[1], q[2], q[3]}, "four.sspc");
  REQUIRE(four.points_in == one.points_in);
  REQUIRE(one.tiles > 1);

  // The same grid and the same coding: the probe that sets the halo is a
  // hash sample of the point set, and each tile codes its points in their
  // canonical order. Only the source list (four files, not one) differs.
  const auto a = tiles_of(s.dir.file("one.sspc")), b = tiles_of(s.dir.file("four.sspc"));
  REQUIRE(a.size() == b.size());
  for (std::size_t t = 0; t < a.size(); ++t) {
    CHECK(a[t].point_count == b[t].point_count);
    CHECK(a[t].bbox_min == b[t].bbox_min);
    CHECK(a[t].bbox_max == b[t].bbox_max);
  }
  CHECK(sspc::test::same_coding(s.dir.file("one.sspc"), s.dir.file("four.sspc")));
  const double bytes_ratio = static_cast<double>(four.bytes) / static_cast<double>(one.bytes);
  const double d2_one = s.d2("one.sspc"), d2_four = s.d2("four.sspc");
  INFO("bytes " << one.bytes << " -> " << four.bytes << ", D2 " << d2_one << " -> " << d2_four);
  CHECK(std::abs(bytes_ratio - 1) <= 0.01);
  CHECK(d2_four == d2_one);

  // Any order, a directory, a list: the same bytes.
  s.compress({q[3], q[1], q[0], q[2]}, "shuffled.sspc");
  CHECK(sspc::test::same_file_bytes(s.dir.file("four.sspc"), s.dir.file("shuffled.sspc")));
  s.compress(sspc::io::expand_point_inputs({s.dir.file("tiles")}), "directory.sspc");
  CHECK(sspc::test::same_file_bytes(s.dir.file("four.sspc"), s.dir.file("directory.sspc")));
  std::ofstream(s.dir.file("list.txt")) << "# the scene\ntiles/d.las\n\n" << q[1] << "\n  tiles/c.las\ntiles/a.las\n";
  s.compress(sspc::io::expand_point_inputs({"@" + s.dir.file("list.txt")}), "list.sspc");
  CHECK(sspc::test::same_file_bytes(s.dir.file("four.sspc"), s.dir.file("list.sspc")));

  // The container lists the sources, in the canonical order.
  const auto reader = sspc::io::ContainerReader::open_file(s.dir.file("shuffled.sspc"));
  const SourceMetadata m = sspc::io::parse_source_metadata(reader.metadata(), reader.name());
  REQUIRE(m.sources.size() == 4);
  std::uint64_t listed = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(m.sources[i].name == std::string(1, char('a' + i)) + ".las");
    listed += m.sources[i].points;
  }
  CHECK(listed == one.points_in);
  CHECK(m.las == kFrame.las);
}

TEST_CASE("files that disagree are refused, scales merge to the finest", "[streaming][multi]") {
  sspc::test::ScratchDir dir("multi-frames");
  const std::vector<double> west = {0, 0, 0, 1, 1, 1, 2, 0, 1}, east = {10, 0, 0, 11, 1, 1, 12, 0, 2};
  write_points(dir.file("a.las"), west, &kFrame);

  SECTION("another coordinate system") {
    const SourceMetadata other = las_frame(0.001, {0, 0, 0}, "PROJCS[\"elsewhere\"]");
    write_points(dir.file("b.las"), east, &other);
    CHECK(code_of([&] { sspc::io::MultiFileReader({dir.file("a.las"), dir.file("b.las")}, {}); }) ==
          ErrorCode::InvalidArgument);
  }
  SECTION("a coarser scale and another offset") {
    const SourceMetadata coarse = las_frame(0.01, {10, 0, 0}, "PROJCS[\"local\"]");
    write_points(dir.file("b.las"), east, &coarse);
    const auto r = sspc::io::open_scene_reader({dir.file("b.las"), dir.file("a.las")}, {});
    REQUIRE(r->metadata().las.has_value());
    CHECK(r->metadata().las->scale == kFrame.las->scale);
    CHECK(r->metadata().las->offset == std::array<double, 3>{0, 0, 0});
    CHECK(r->notes().size() == 2);
    const auto points = sspc::io::read_all(*r).xyz;
    CHECK(points.size() == west.size() + east.size());
    CHECK(points[0] == 0);  // a.las first, whatever the order given
    CHECK(r->metadata().sources.size() == 2);
  }
  SECTION("other attributes") {
    SourceMetadata with_rgb = kFrame;
    with_rgb.las->point_format = 2;
    write_points(dir.file("b.las"), east, &with_rgb);
    std::string message;
    try {
      sspc::io::MultiFileReader({dir.file("a.las"), dir.file("b.las")}, {});
    } catch (const sspc::Error& e) {
      message = e.what();
      CHECK(e.code() == ErrorCode::InvalidArgument);
    }
    INFO(message);
    CHECK(message.find("a.las") != std::string::npos);
    CHECK(message.find("red") != std::string::npos);
    // The shared attributes, as the message suggests, read together.
    const auto r = sspc::io::open_scene_reader({dir.file("a.las"), dir.file("b.las")},
                                               sspc::io::parse_attribute_selection("intensity,classification"));
    CHECK(sspc::io::read_all(*r).size() == 6);
  }
  SECTION("normals in one file only") {
    write_points(dir.file("a.ply"), west, nullptr, true);
    write_points(dir.file("b.ply"), east, nullptr, false);
    CHECK(code_of([&] { sspc::io::MultiFileReader({dir.file("a.ply"), dir.file("b.ply")}, {}); }) ==
          ErrorCode::InvalidArgument);
  }
  SECTION("a file given twice, a directory without point files") {
    std::filesystem::create_directories(dir.file("empty"));
    CHECK(code_of([&] { sspc::io::expand_point_inputs({dir.file("a.las"), dir.file("empty/../a.las")}); }) ==
          ErrorCode::InvalidArgument);
    CHECK(code_of([&] { sspc::io::expand_point_inputs({dir.file("empty")}); }) == ErrorCode::InvalidArgument);
  }
}

TEST_CASE("source metadata version 2 lists the sources; version 1 still reads", "[io][multi]") {
  SourceMetadata m = kFrame;
  m.sources = {{"a.laz", 12}, {"b.laz", 1u << 31}};
  const auto bytes = sspc::io::serialize_source_metadata(m);
  CHECK(bytes[0] == 2);
  CHECK(sspc::io::parse_source_metadata(bytes, "blob") == m);
  m.sources.clear();
  const auto v1 = sspc::io::serialize_source_metadata(m);
  CHECK(v1[0] == 1);
  CHECK(sspc::io::parse_source_metadata(v1, "blob") == m);
  // Version 2 with an empty list is not the one form of that metadata.
  std::vector<std::uint8_t> empty_list = v1;
  empty_list[0] = 2;
  empty_list.insert(empty_list.end(), {0, 0, 0, 0});
  CHECK(code_of([&] { sspc::io::parse_source_metadata(empty_list, "blob"); }) == ErrorCode::Corrupted);
  std::vector<std::uint8_t> cut = bytes;
  cut.pop_back();
  CHECK(code_of([&] { sspc::io::parse_source_metadata(cut, "blob"); }) == ErrorCode::Truncated);
}
