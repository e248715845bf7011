// XYZ / CSV text: writer -> reader round trips, the column rules (header
// names, CloudCompare comment header, first numeric columns, an explicit
// list), separators, comments, and errors naming the line.
#include <cmath>

#include "io/point_format.hpp"
#include "io/point_writer.hpp"
#include "io/source_metadata.hpp"
#include "io/xyz_reader.hpp"
#include "io/xyz_writer.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

using test::read_bytes;
using test::require_error;
using test::Rng;
using test::TempDir;
using test::to_bytes;

PointBlock read_xyz(const std::string& text, const std::vector<std::size_t>& columns = {}) {
  return read_all(*open_xyz_reader_from_bytes(to_bytes(text), "test.xyz", columns));
}

}  // namespace

TEST_CASE("xyz round trips: space and csv, float and double, normals or not", "[io][xyz]") {
  TempDir dir("xyz-round-trip");
  Rng rng(11);
  PointBlock points;
  for (int i = 0; i < 300; ++i) {
    points.xyz.push_back(rng.uniform(-1e6, 1e7));
    points.normals.push_back(static_cast<float>(rng.uniform(-1, 1)));
  }
  points.xyz[4] = -std::numeric_limits<double>::infinity();
  for (const char* name : {"p.xyz", "p.csv", "p.txt"}) {
    for (bool wide : {false, true}) {
      for (bool normals : {false, true}) {
        CAPTURE(name, wide, normals);
        PointBlock block = points;
        if (!normals) block.normals.clear();
        const std::string path = dir.file(name);
        XyzWriter writer(path, {std::string(name) == "p.csv", normals, wide, 100});
        writer.write(block);
        writer.commit();
        auto reader = open_point_reader(path);
        CHECK(reader->metadata().format == PointFormat::Xyz);
        REQUIRE(reader->point_count() == 100);
        CHECK(reader->has_normals() == (normals && std::string(name) == "p.csv"));
        const PointBlock back = read_all(*reader);
        std::size_t bad = 0;
        for (std::size_t i = 0; i < back.xyz.size(); ++i) {
          const double e = wide ? points.xyz[i] : static_cast<float>(points.xyz[i]);
          if (wide ? back.xyz[i] != e : static_cast<float>(back.xyz[i]) != e) ++bad;
        }
        CHECK(bad == 0);
        if (reader->has_normals()) CHECK(back.normals == points.normals);
      }
    }
  }
}

TEST_CASE("xyz writer text", "[io][xyz]") {
  TempDir dir("xyz-text");
  PointBlock b;
  b.xyz = {636000.25, 8480000.5, 0.1, 1, 2, 3};
  b.normals = {0, 0, 1, 0.5f, -0.5f, 0};
  XyzWriter csv(dir.file("a.csv"), {true, true, true, std::nullopt});
  csv.write(b);
  csv.commit();
  CHECK(read_bytes(dir.file("a.csv")) ==
        to_bytes("x,y,z,nx,ny,nz\n636000.25,8480000.5,0.1,0,0,1\n1,2,3,0.5,-0.5,0\n"));
  b.normals.clear();
  XyzWriter plain(dir.file("a.xyz"), {false, false, true, std::nullopt});
  plain.write(b);
  plain.commit();
  CHECK(read_bytes(dir.file("a.xyz")) == to_bytes("636000.25 8480000.5 0.1\n1 2 3\n"));
}

TEST_CASE("xyz writer keeps a LAS input's grid of decimals", "[io][xyz]") {
  TempDir dir("xyz-grid");
  PointBlock b;
  b.xyz = {636000.25, 8480000.5, 0.1, 1, 2, 3.004999};
  XyzWriterOptions o{false, false, true, std::nullopt};
  o.coordinate_decimals = 2;
  XyzWriter grid(dir.file("g.xyz"), o);
  grid.write(b);
  grid.commit();
  CHECK(read_bytes(dir.file("g.xyz")) == to_bytes("636000.25 8480000.50 0.10\n1.00 2.00 3.00\n"));
  // Through open_point_writer, from the frame of a LAS file of scale 0.01.
  SourceMetadata m;
  m.format = PointFormat::Las;
  m.las = LasFrame{};
  m.las->scale = {0.01, 0.01, 0.01};
  PointWriterOptions w;
  w.metadata = &m;
  w.double_precision = true;
  auto writer = open_point_writer(dir.file("h.xyz"), w);
  writer->write(b);
  writer->commit();
  CHECK(read_bytes(dir.file("h.xyz")) == read_bytes(dir.file("g.xyz")));
}

TEST_CASE("xyz reader column rules", "[io][xyz]") {
  SECTION("whitespace, comments and blank lines") {
    const PointBlock b = read_xyz("# scan\n// more\n\n 1 2 3\n\t4\t5 6 7 8\n\n");
    CHECK(b.xyz == std::vector<double>{1, 2, 3, 4, 5, 6});
    CHECK_FALSE(b.has_normals());
  }
  SECTION("the first three numeric columns, after a label") {
    CHECK(read_xyz("p1 1 2 3 255\np2 4 5 6 0\n").xyz == std::vector<double>{1, 2, 3, 4, 5, 6});
  }
  SECTION("a csv header in any order, with normals") {
    const PointBlock b = read_xyz("id,Z,Y,X,NX,NY,NZ\n0, 3, 2, 1, 0, 0, 1\n1,6,5,4,1,0,0\n");
    CHECK(b.xyz == std::vector<double>{1, 2, 3, 4, 5, 6});
    CHECK(b.normals == std::vector<float>{0, 0, 1, 1, 0, 0});
  }
  SECTION("quoted names and normal_x spelling, semicolons") {
    const PointBlock b = read_xyz("\"x\";\"y\";\"z\";normal_x;normal_y;normal_z\n1;2;3;0;1;0\n");
    CHECK(b.xyz == std::vector<double>{1, 2, 3});
    CHECK(b.normals == std::vector<float>{0, 1, 0});
  }
  SECTION("a CloudCompare comment header") {
    const PointBlock b = read_xyz("//X,Y,Z,R,G,B,Nx,Ny,Nz\n1,2,3,9,9,9,0,0,-1\n");
    CHECK(b.xyz == std::vector<double>{1, 2, 3});
    CHECK(b.normals == std::vector<float>{0, 0, -1});
  }
  SECTION("columns given") {
    const PointBlock b = read_xyz("9 1 2 3 0 0 1\n", parse_column_list("3,2,1,4,5,6"));
    CHECK(b.xyz == std::vector<double>{3, 2, 1});
    CHECK(b.normals == std::vector<float>{0, 0, 1});
  }
  SECTION("nan and inf pass through") {
    const PointBlock b = read_xyz("nan 1 inf\n-inf +2 NaN\n");
    CHECK(std::isnan(b.xyz[0]));
    CHECK(std::isinf(b.xyz[2]));
    CHECK(b.xyz[4] == 2);
  }
  SECTION("comments only: no points") {
    CHECK(open_xyz_reader_from_bytes(to_bytes("# nothing\n"), "e.xyz")->point_count() == 0);
  }
}

TEST_CASE("xyz reader errors name the line", "[io][xyz][errors]") {
  require_error([] { read_xyz("1 2 3\n4 five 6\n"); }, ErrorCode::Corrupted,
                "test.xyz: line 2: \"five\" in column 1 is not a number");
  require_error([] { read_xyz("1 2 3\n4 5\n"); }, ErrorCode::Corrupted,
                "test.xyz: line 2: 2 columns, column 2 is needed");
  require_error([] { read_xyz("x y z\n1 2 3\nfoo bar\n"); }, ErrorCode::Corrupted,
                "test.xyz: line 3: \"foo\" in column 0 is not a number");
  require_error([] { read_xyz("a b\nc d\n"); }, ErrorCode::Corrupted,
                "test.xyz: line 2: fewer than three numeric columns");
  require_error([] { read_xyz("1 2 3\n", {0, 1}); }, ErrorCode::InvalidArgument,
                "give 3 (x y z) or 6");
  require_error([] { parse_column_list("0,1,x"); }, ErrorCode::InvalidArgument,
                "\"x\" is not a column index");
  require_error([] { parse_column_list("0,1"); }, ErrorCode::InvalidArgument, "give 3");
}

}  // namespace sspc::io
