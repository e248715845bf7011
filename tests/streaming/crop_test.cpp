// A crop on input (compress --bbox) gives the bytes of compressing a copy
// cropped beforehand (convert --bbox), on a LAS file and on a COPC file
// (which then reads only the octree nodes meeting the box), over several
// tiles so that all three bucketing reads see the crop. Skipped when the
// shared data is absent.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "io/container_reader.hpp"
#include "io/point_format.hpp"
#include "io/region_filter.hpp"
#include "io/source_metadata.hpp"
#include "streaming/compressor.hpp"
#include "streaming/converter.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

std::vector<std::uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The part of the cloud's x and y extents from `lo` to `hi` (z whole).
sspc::io::RegionBox part_of(const std::string& path, double lo, double hi) {
  const sspc::io::PointBlock all = sspc::io::read_all(*sspc::io::open_point_reader(path));
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<double, 3> min{kInf, kInf, kInf}, max{-kInf, -kInf, -kInf};
  for (std::size_t i = 0; i < all.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      min[a] = std::min(min[a], all.xyz[3 * i + a]);
      max[a] = std::max(max[a], all.xyz[3 * i + a]);
    }
  sspc::io::RegionBox box{};
  for (int a = 0; a < 3; ++a) {
    const double l = a < 2 ? lo : 0, h = a < 2 ? hi : 1;
    box[a] = min[a] + l * (max[a] - min[a]);
    box[3 + a] = min[a] + h * (max[a] - min[a]);
  }
  return box;
}

void check_crop_matches_cropped_copy(const std::string& name, double lo, double hi) {
  const std::string input = std::string(SSPC_SHARED_DATA) + "/las/" + name;
  if (!std::filesystem::exists(input)) {
    WARN("skipped: " << input << " is absent");
    return;
  }
  INFO(name);
  sspc::test::ScratchDir dir("crop");
  const sspc::io::RegionBox box = part_of(input, lo, hi);
  // The copy keeps the input's file name: the container records it.
  std::filesystem::create_directories(dir.file("cut"));
  const std::string copy = dir.file("cut/" + name);
  sspc::streaming::ConvertOptions cut;
  cut.input = input;
  cut.output = copy;
  cut.box = sspc::streaming::QueryBox{{box[0], box[1], box[2]}, {box[3], box[4], box[5]}};
  const auto converted = sspc::streaming::convert_file(cut);
  REQUIRE(converted.points_out > 0);
  REQUIRE(converted.points_out < converted.points_in);

  sspc::streaming::CompressOptions c;
  c.codec.error = 0.05;
  c.tile_points = converted.points_out / 3 + 1;  // a few tiles: every read counts
  c.threads = 2;
  c.inputs = {copy};
  c.output = dir.file("copy.sspc");
  const auto from_copy = sspc::streaming::compress_file(c);
  CHECK(from_copy.tiles > 1);
  c.inputs = {input};
  c.output = dir.file("cropped.sspc");
  c.crop = box;
  const auto cropped = sspc::streaming::compress_file(c);
  CHECK(cropped.points_in == converted.points_out);
  CHECK(cropped.tiles == from_copy.tiles);
  CHECK(file_bytes(dir.file("cropped.sspc")) == file_bytes(dir.file("copy.sspc")));
}

TEST_CASE("compress with a crop gives the bytes of a cropped copy: LAS", "[streaming][crop]") {
  check_crop_matches_cropped_copy("autzen_trim.las", 0.25, 0.75);
}

TEST_CASE("compress with a crop gives the bytes of a cropped copy: COPC", "[streaming][crop]") {
  check_crop_matches_cropped_copy("1.2-with-color.copc.laz", 0.2, 0.9);
  check_crop_matches_cropped_copy("lone-star.copc.laz", 0.3, 0.6);
}

TEST_CASE("a crop reaches every COPC file of a scene: each reads only the nodes that meet it", "[streaming][crop]") {
  const std::string input = std::string(SSPC_SHARED_DATA) + "/las/lone-star.copc.laz";
  if (!std::filesystem::exists(input)) {
    WARN("skipped: " << input << " is absent");
    return;
  }
  sspc::test::ScratchDir dir("crop-scene");
  std::filesystem::copy_file(input, dir.file("a.copc.laz"));
  std::filesystem::copy_file(input, dir.file("b.copc.laz"));
  const sspc::io::RegionBox box = part_of(input, 0.3, 0.5);
  sspc::streaming::CompressOptions c;
  c.codec.error = 0.05;
  c.crop = box;
  c.inputs = {input};
  c.output = dir.file("one.sspc");
  const auto one = sspc::streaming::compress_file(c);
  c.inputs = {dir.file("a.copc.laz"), dir.file("b.copc.laz")};
  c.output = dir.file("two.sspc");
  const auto two = sspc::streaming::compress_file(c);
  CHECK(two.points_in == 2 * one.points_in);
  // What each file gave the scene: the points of the nodes read, not all.
  const auto reader = sspc::io::open_point_reader(input);
  const auto scene = sspc::io::ContainerReader::open_file(dir.file("two.sspc"));
  const auto sources = sspc::io::parse_source_metadata(scene.metadata(), scene.name()).sources;
  REQUIRE(sources.size() == 2);
  for (const auto& f : sources) {
    INFO(f.name << ": " << f.points << " of " << reader->point_count());
    CHECK(f.points >= one.points_in);
    CHECK(f.points < reader->point_count() / 2);
  }
}

TEST_CASE("a crop box that is empty on an axis is refused", "[streaming][crop]") {
  sspc::streaming::CompressOptions c;
  c.inputs = {std::string(SSPC_SHARED_DATA) + "/las/autzen_trim.las"};
  if (!std::filesystem::exists(c.inputs[0])) return;
  sspc::test::ScratchDir dir("crop-empty");
  c.output = dir.file("x.sspc");
  c.crop = sspc::io::RegionBox{0, 0, 0, -1, 1, 1};
  CHECK(sspc::test::code_of([&] { sspc::streaming::compress_file(c); }) == sspc::ErrorCode::InvalidArgument);
}

}  // namespace
