// PCD: writer -> reader round trips for both encodings and precisions, files
// laid out as PCL writes them, and errors by code.
#include <cmath>
#include <cstring>

#include "io/pcd_reader.hpp"
#include "io/pcd_writer.hpp"
#include "io/source_metadata.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

using test::read_bytes;
using test::require_error;
using test::Rng;
using test::TempDir;
using test::to_bytes;

PointBlock random_points(std::size_t n, bool normals, std::uint64_t seed) {
  Rng rng(seed);
  PointBlock b;
  for (std::size_t i = 0; i < 3 * n; ++i) {
    b.xyz.push_back(rng.uniform(-1e3, 1e3));
    if (normals) b.normals.push_back(static_cast<float>(rng.uniform(-1, 1)));
  }
  b.xyz[0] = std::nan("");  // passed through by readers
  return b;
}

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

PointBlock read_pcd(const std::string& text) {
  return read_all(*open_pcd_reader_from_bytes(to_bytes(text), "test.pcd"));
}

const char* kHeader =
    "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";

}  // namespace

TEST_CASE("pcd round trips: ascii and binary, float and double, normals or not",
          "[io][pcd]") {
  TempDir dir("pcd-round-trip");
  for (bool ascii : {false, true}) {
    for (bool wide : {false, true}) {
      for (bool normals : {false, true}) {
        for (bool known : {false, true}) {
          CAPTURE(ascii, wide, normals, known);
          const PointBlock points = random_points(50, normals, 3);
          const std::string path = dir.file("r.pcd");
          {
            PcdWriter writer(path, {ascii, normals, wide,
                                    known ? std::optional<std::uint64_t>(50) : std::nullopt});
            PointBlock first = points, second;
            first.xyz.resize(60);
            second.xyz.assign(points.xyz.begin() + 60, points.xyz.end());
            if (normals) {
              first.normals.resize(60);
              second.normals.assign(points.normals.begin() + 60, points.normals.end());
            }
            writer.write(first);
            writer.write(second);
            writer.commit();
          }
          auto reader = open_pcd_reader(path);
          REQUIRE(reader->point_count() == 50);
          CHECK(reader->has_normals() == normals);
          CHECK(reader->metadata().format == PointFormat::Pcd);
          const PointBlock back = read_all(*reader);
          REQUIRE(back.xyz.size() == points.xyz.size());
          std::size_t bad = 0;
          for (std::size_t i = 0; i < back.xyz.size(); ++i) {
            const double e = wide ? points.xyz[i] : static_cast<float>(points.xyz[i]);
            if (!same(e, back.xyz[i])) ++bad;
          }
          CHECK(bad == 0);
          CHECK(back.normals == points.normals);
        }
      }
    }
  }
}

TEST_CASE("pcd writer header, with the count patched at commit", "[io][pcd]") {
  TempDir dir("pcd-header");
  const std::string path = dir.file("h.pcd");
  PcdWriter writer(path, {true, false, false, std::nullopt});
  PointBlock b;
  b.xyz = {1, 2, 3};
  writer.write(b);
  writer.commit();
  CHECK(read_bytes(path) == to_bytes(std::string(kHeader) +
                                     "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                     "WIDTH 1                   \nHEIGHT 1\n"
                                     "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1                   \n"
                                     "DATA ascii\n1 2 3\n"));
}

TEST_CASE("pcd reader: PCL-style files with other fields, counts and types", "[io][pcd]") {
  SECTION("ascii with rgb, a multi-valued field and an organized size") {
    const PointBlock b = read_pcd(std::string(kHeader) +
                                  "FIELDS x y z rgb hist normal_x normal_y normal_z\n"
                                  "SIZE 4 4 4 4 2 4 4 4\nTYPE F F F F U F F F\n"
                                  "COUNT 1 1 1 1 3 1 1 1\nWIDTH 2\nHEIGHT 2\n"
                                  "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n"
                                  "1 2 3 4.2e+06 1 2 3 0 0 1\n"
                                  "nan nan nan 0 0 0 0 nan nan nan\n\n"
                                  "-1 -2 -3 0 9 9 9 1 0 0\n"
                                  "0.5 0.25 0.125 0 0 0 0 0 1 0");
    REQUIRE(b.size() == 4);
    CHECK(b.xyz[0] == 1);
    CHECK(std::isnan(b.xyz[3]));
    CHECK(b.xyz[8] == -3);
    CHECK(b.xyz[9] == 0.5);
    CHECK(b.normals[2] == 1);
    CHECK(b.normals[6] == 1);
  }
  SECTION("binary with integer coordinates and padding") {
    std::string text = std::string(kHeader) +
                       "FIELDS x y z _ intensity\nSIZE 2 4 8 1 1\nTYPE I U I U U\n"
                       "WIDTH 1\nHEIGHT 1\nDATA binary\n";
    std::vector<std::uint8_t> bytes = to_bytes(text);
    const std::uint8_t record[] = {0xFE, 0xFF, 7, 0, 0, 0, 0xFD, 0xFF, 0xFF, 0xFF,
                                   0xFF, 0xFF, 0xFF, 0xFF, 0, 99};
    bytes.insert(bytes.end(), record, record + sizeof record);
    const PointBlock b = read_all(*open_pcd_reader_from_bytes(bytes, "test.pcd"));
    CHECK(b.xyz == std::vector<double>{-2, 7, -3});
  }
}

TEST_CASE("pcd reader errors", "[io][pcd][errors]") {
  const std::string fields = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  const auto fails = [](const std::string& text, ErrorCode code, const char* fragment) {
    require_error([&] { read_pcd(text); }, code, fragment);
    require_error([&] { read_pcd(text); }, code, "test.pcd: ");
  };
  SECTION("binary_compressed is refused") {
    fails(std::string(kHeader) + fields + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n",
          ErrorCode::InvalidArgument, "binary_compressed is not supported");
  }
  SECTION("no DATA") { fails(std::string(kHeader) + fields, ErrorCode::Corrupted, "no DATA line"); }
  SECTION("POINTS disagrees with WIDTH * HEIGHT") {
    fails(std::string(kHeader) + fields + "WIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n",
          ErrorCode::Corrupted, "POINTS 3 is not WIDTH * HEIGHT = 4");
  }
  SECTION("no z") {
    fails(std::string(kHeader) + "FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 0\nDATA ascii\n",
          ErrorCode::Corrupted, "no single-valued field z");
  }
  SECTION("SIZE list of the wrong length") {
    fails(std::string(kHeader) + "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 0\nDATA ascii\n",
          ErrorCode::Corrupted, "3 FIELDS but 2 SIZE");
  }
  SECTION("float of 2 bytes") {
    fails(std::string(kHeader) + "FIELDS x y z\nSIZE 2 4 4\nTYPE F F F\nWIDTH 0\nDATA ascii\n",
          ErrorCode::Corrupted, "not a PCD value type");
  }
  SECTION("unknown keyword") {
    fails(std::string(kHeader) + "COLOUR red\n", ErrorCode::Corrupted, "line 3: unknown header keyword");
  }
  SECTION("huge declared count, binary") {
    fails(std::string(kHeader) + fields + "WIDTH 1000000000000\nHEIGHT 1\nDATA binary\n",
          ErrorCode::Truncated, "the file holds at most 0");
  }
  SECTION("ascii file short of points") {
    fails(std::string(kHeader) + fields + "WIDTH 5\nHEIGHT 1\nDATA ascii\n1 2 3\n4 5 6\n7 8 9\n",
          ErrorCode::Truncated, "points of at least 6 bytes");
    fails(std::string(kHeader) + fields + "WIDTH 2\nHEIGHT 1\nDATA ascii\n1 2 3\n\n\n\n\n\n",
          ErrorCode::Truncated, "line 16: file ends after 1 of 2 points");
  }
  SECTION("a value that is not a number") {
    fails(std::string(kHeader) + fields + "WIDTH 1\nHEIGHT 1\nDATA ascii\n1 two 3\n",
          ErrorCode::Corrupted, "line 10: \"two\" is not a number (point 0, field y)");
  }
  SECTION("too many and too few values") {
    fails(std::string(kHeader) + fields + "WIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3 4\n",
          ErrorCode::Corrupted, "more than 3 values");
    fails(std::string(kHeader) + fields + "WIDTH 1\nHEIGHT 1\nDATA ascii\n1 2     \n",
          ErrorCode::Truncated, "has 2 of its 3 values");
  }
}

}  // namespace sspc::io
