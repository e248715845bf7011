// Format detection from the content (whatever the name says), the
// open_point_reader / open_point_writer entry points, and the rule that a
// failed write leaves nothing under the target name.
#include <filesystem>

#include "io/las_format.hpp"
#include "io/point_format.hpp"
#include "io/point_writer.hpp"
#include "io/source_metadata.hpp"
#include "io_test_support.hpp"
#include "las_test_support.hpp"

namespace sspc::io {
namespace {

using test::require_error;
using test::TempDir;
using test::to_bytes;
using test::write_bytes;

PointBlock sample(bool normals) {
  PointBlock b;
  b.xyz = {636000.5, 8480000.25, 12.5, 636001, 8480001, 13};
  if (normals) b.normals = {0, 0, 1, 0, 1, 0};
  return b;
}

void write_with(const std::string& path, const PointWriterOptions& options) {
  auto writer = open_point_writer(path, options);
  writer->write(sample(options.write_normals));
  writer->commit();
}

}  // namespace

TEST_CASE("detection goes by the content, not the name", "[io][format]") {
  TempDir dir("detect");
  const std::string wrong = dir.file("cloud.dat");
  const std::pair<const char*, PointFormat> cases[] = {
      {"p.ply", PointFormat::Ply}, {"p.las", PointFormat::Las},
      {"p.pcd", PointFormat::Pcd}, {"p.xyz", PointFormat::Xyz}};
  for (const auto& [name, format] : cases) {
    CAPTURE(name);
    write_with(dir.file(name), {});
    std::filesystem::rename(dir.file(name), wrong);
    CHECK(detect_point_format(wrong) == format);
    auto reader = open_point_reader(wrong);
    CHECK(reader->metadata().format == format);
    const PointBlock back = read_all(*reader);
    REQUIRE(back.size() == 2);
    CHECK(back.xyz[2] == 12.5);
  }
  const auto detect = [](const std::string& text, const std::string& name = "f.bin") {
    return detect_point_format(to_bytes(text), name);
  };
  CHECK(detect("ply\r\nformat ascii 1.0\r\n") == PointFormat::Ply);
  CHECK(detect("VERSION .7\nFIELDS x y z\n") == PointFormat::Pcd);
  CHECK(detect("FIELDS x y z\n") == PointFormat::Pcd);
  CHECK(detect("x,y,z\n1,2,3\n") == PointFormat::Xyz);
  CHECK(detect("// CloudCompare\n1;2;3\n") == PointFormat::Xyz);
  CHECK(detect("", "empty.csv") == PointFormat::Xyz);
  require_error([&] { detect(""); }, ErrorCode::Corrupted, "f.bin: byte offset 0: empty file");
  // A name saying a binary format is believed when the content says nothing
  // else, so that the format's reader reports the problem.
  CHECK(detect("OFF\n3 1 0\n0 0 0\n", "mesh.ply") == PointFormat::Ply);
  CHECK(detect("OFF\n3 1 0\n0 0 0\n", "mesh.off") == PointFormat::Xyz);
  CHECK(detect("", "empty.las") == PointFormat::Las);
  CHECK(detect("FIELDS x y z\n", "cloud.ply") == PointFormat::Pcd);
  require_error([&] { detect("hello world\nfoo bar\n"); }, ErrorCode::Corrupted, "f.bin: byte offset 0");
  require_error([&] { detect(std::string("\x7f" "ELF\0\0", 6)); }, ErrorCode::Corrupted, "not a point file");
  require_error([] { detect_point_format("/nonexistent/dir/cloud.ply"); }, ErrorCode::Io,
                "/nonexistent/dir/cloud.ply");
}

TEST_CASE("LAZ is LAS by its compression bit or its name; without its LASzip record it is refused",
          "[io][format][las]") {
  test::LasSpec s;
  s.point_format = 0x80 | 1;
  s.record_length = 28;
  const auto laz = test::las_file(s, {}, {});
  CHECK(detect_point_format(laz, "scan.las") == PointFormat::Las);
  require_error([&] { open_point_reader_from_bytes(laz, "scan.las"); }, ErrorCode::Corrupted,
                "scan.las: a LAZ file (compressed point format) without its \"laszip encoded\" record");
  s.point_format = 1;
  CHECK(detect_point_format(test::las_file(s, {}, {}), "scan.LAZ") == PointFormat::Las);
}

TEST_CASE("open_point_writer picks the format from the extension", "[io][format]") {
  TempDir dir("writer-dispatch");
  for (const char* name : {"a.ply", "a.PCD", "a.xyz", "a.txt", "a.csv"}) {
    for (bool ascii : {false, true}) {
      CAPTURE(name, ascii);
      PointWriterOptions options;
      options.ascii = ascii;
      options.write_normals = true;
      options.double_precision = true;
      write_with(dir.file(name), options);
      const PointBlock back = read_all(*open_point_reader(dir.file(name)));
      CHECK(back.xyz == sample(true).xyz);
    }
  }
  require_error([&] { open_point_writer(dir.file("a.obj"), {}); }, ErrorCode::InvalidArgument,
                "extension \".obj\" names no point format");
  {
    auto laz = open_point_writer(dir.file("a.laz"), {});
    laz->write(sample(false));
    laz->commit();
    CHECK(read_all(*open_point_reader(dir.file("a.laz"))).xyz.size() == sample(false).xyz.size());
  }
  require_error([&] { open_point_writer(dir.file("noext"), {}); }, ErrorCode::InvalidArgument,
                "extension \"\"");
  PointWriterOptions forced;
  forced.format = PointFormat::Pcd;
  write_with(dir.file("forced.bin"), forced);
  CHECK(detect_point_format(dir.file("forced.bin")) == PointFormat::Pcd);
}

TEST_CASE("a LAS input's frame goes through the writer options", "[io][format][las]") {
  TempDir dir("writer-metadata");
  SourceMetadata metadata;
  metadata.format = PointFormat::Las;
  metadata.las = LasFrame{};
  metadata.las->scale = {0.25, 0.25, 0.25};
  metadata.las->offset = {636000, 8480000, 0};
  metadata.las->kept_records = {{"LASF_Projection", 2112, "wkt", to_bytes("GEOGCS[]")}};
  PointWriterOptions options;
  options.metadata = &metadata;
  options.write_normals = true;  // LAS stores none: ignored
  write_with(dir.file("m.las"), options);
  auto reader = open_point_reader(dir.file("m.las"));
  CHECK(reader->metadata().las->kept_records == metadata.las->kept_records);
  CHECK(reader->metadata().las->scale == metadata.las->scale);
  CHECK(read_all(*reader).xyz == sample(false).xyz);  // every value is on the 0.25 grid
}

TEST_CASE("every writer leaves nothing when it fails or is abandoned", "[io][format]") {
  TempDir dir("writer-atomic");
  for (const char* name : {"a.ply", "a.las", "a.pcd", "a.xyz"}) {
    CAPTURE(name);
    {
      PointWriterOptions options;
      options.point_count = 5;
      auto writer = open_point_writer(dir.file(name), options);
      writer->write(sample(false));
      CHECK(writer->points_written() == 2);
      CHECK(writer->path() == dir.file(name));
      require_error([&] { writer->commit(); }, ErrorCode::InvalidArgument,
                    "2 points written, the header declares 5");
    }
    CHECK(dir.entries().empty());
    {
      auto writer = open_point_writer(dir.file(name), {});
      writer->write(sample(false));
    }
    CHECK(dir.entries().empty());
  }
  PointWriterOptions options;
  options.write_normals = true;
  auto writer = open_point_writer(dir.file("n.pcd"), options);
  require_error([&] { writer->write(sample(false)); }, ErrorCode::InvalidArgument, "normal values");
}

}  // namespace sspc::io
