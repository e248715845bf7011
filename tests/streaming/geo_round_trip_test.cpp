// A geo-referenced LAS through compress and decompress: coordinates in the
// millions keep their precision (doubles inside, seeds quantized from a
// stored origin), and the decoded LAS comes back in the input's frame, with
// its scale, offset and coordinate-system records.
#include <catch2/catch.hpp>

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

sspc::io::SourceMetadata utm_frame() {
  sspc::io::LasFrame las;
  las.version_minor = 2;
  las.point_format = 1;
  las.scale = {0.001, 0.001, 0.001};
  las.offset = {kEast, kNorth, 0};
  las.system_identifier = "survey";
  las.crs_records.push_back({"LASF_Projection", 2112, "OGC WKT", {'P', 'R', 'O', 'J', 'C', 'S', 0}});
  sspc::io::SourceMetadata m;
  m.format = sspc::io::PointFormat::Las;
  m.las = las;
  return m;
}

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
  c.input = dir.file("in.las");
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
  CHECK(back.crs_records == frame.las->crs_records);
  const std::vector<double> output = sspc::io::read_all(*reader).xyz;
  const auto m = sspc::engine::compare_clouds(input, output);
  INFO("D2 " << m.d2_rmse << ", points " << m.points_ref << " -> " << m.points_test);
  // The same bound as the relief round trip in local coordinates: no
  // precision lost to the millions.
  CHECK(m.d2_rmse < 1.5 * 0.1);
  CHECK(std::abs(double(m.points_test) - double(m.points_ref)) < 0.1 * m.points_ref);
}
