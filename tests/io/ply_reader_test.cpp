// The PLY reader on hand-made files: extra properties, elements before and
// after the vertices, list properties, integer coordinates, CRLF, block
// reads, and the real scan when it is present.
#include <cstring>
#include <filesystem>

#include "io/byte_order.hpp"
#include "io/ply_reader.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

using test::to_bytes;

using Body = test::PlyBody;

PointBlock read_bytes_all(const std::vector<std::uint8_t>& bytes) {
  return read_all(*open_ply_reader_from_bytes(bytes, "test.ply"));
}

}  // namespace

TEST_CASE("ply reader picks x y z among other properties in any order", "[io][ply]") {
  const bool big = GENERATE(false, true);
  const std::string header = std::string("ply\nformat ") +
                             (big ? "binary_big_endian" : "binary_little_endian") +
                             " 1.0\n"
                             "comment made by hand\n"
                             "obj_info scanner none\n"
                             "element vertex 2\n"
                             "property uchar red\n"
                             "property double z\n"
                             "property float x\n"
                             "property short intensity\n"
                             "property float y\n"
                             "end_header\n";
  Body body(big);
  body.put<std::uint8_t>(255).put(3.25).put(1.5f).put<std::int16_t>(-7).put(2.5f);
  body.put<std::uint8_t>(0).put(-6.0).put(-4.0f).put<std::int16_t>(9).put(-5.0f);
  auto reader = open_ply_reader_from_bytes(body.after(header), "test.ply");
  CHECK_FALSE(reader->has_normals());
  const PointBlock p = read_all(*reader);
  CHECK(p.xyz == std::vector<double>{1.5, 2.5, 3.25, -4, -5, -6});
  CHECK(p.normals.empty());
}

TEST_CASE("ply reader converts integer coordinates of every type", "[io][ply]") {
  const bool big = GENERATE(false, true);
  const std::string header = std::string("ply\nformat ") +
                             (big ? "binary_big_endian" : "binary_little_endian") +
                             " 1.0\nelement vertex 1\n"
                             "property char x\nproperty uchar y\nproperty short z\n"
                             "property ushort a\nproperty int b\nproperty uint c\n"
                             "property int8 d\nproperty uint32 e\n"
                             "end_header\n";
  Body body(big);
  body.put<std::int8_t>(-128).put<std::uint8_t>(255).put<std::int16_t>(-32768);
  body.put<std::uint16_t>(1).put<std::int32_t>(2).put<std::uint32_t>(3);
  body.put<std::int8_t>(4).put<std::uint32_t>(5);
  CHECK(read_bytes_all(body.after(header)).xyz == std::vector<double>{-128, 255, -32768});

  const std::string wide = std::string("ply\nformat ") +
                           (big ? "binary_big_endian" : "binary_little_endian") +
                           " 1.0\nelement vertex 1\n"
                           "property int32 x\nproperty uint32 y\nproperty uint16 z\n"
                           "end_header\n";
  Body body2(big);
  body2.put<std::int32_t>(-2147483647 - 1).put<std::uint32_t>(4294967295u).put<std::uint16_t>(65535);
  CHECK(read_bytes_all(body2.after(wide)).xyz ==
        std::vector<double>{-2147483648.0, 4294967295.0, 65535});
}

TEST_CASE("ply reader takes normals only when nx ny nz all exist", "[io][ply]") {
  SECTION("all three, stored as double") {
    const std::string h =
        "ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
        "property double nx\nproperty float x\nproperty float y\nproperty float z\n"
        "property double ny\nproperty double nz\nend_header\n";
    Body body(false);
    body.put(0.5).put(1.0f).put(2.0f).put(3.0f).put(-0.25).put(0.1);
    auto reader = open_ply_reader_from_bytes(body.after(h));
    CHECK(reader->has_normals());
    const PointBlock p = read_all(*reader);
    CHECK(p.xyz == std::vector<double>{1, 2, 3});
    CHECK(p.normals == std::vector<float>{0.5f, -0.25f, static_cast<float>(0.1)});
  }
  SECTION("nz missing") {
    const std::string h =
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
        "property float z\nproperty float nx\nproperty float ny\nend_header\n"
        "1 2 3 0.5 0.5\n";
    auto reader = open_ply_reader_from_bytes(to_bytes(h));
    CHECK_FALSE(reader->has_normals());
    CHECK(read_all(*reader).xyz == std::vector<double>{1, 2, 3});
  }
}

TEST_CASE("ply reader skips list elements before and after the vertices", "[io][ply]") {
  const bool big = GENERATE(false, true);
  const std::string format = big ? "binary_big_endian" : "binary_little_endian";
  SECTION("faces first, then vertices, then edges") {
    const std::string h = "ply\nformat " + format +
                          " 1.0\n"
                          "element face 2\nproperty list uchar int vertex_indices\n"
                          "property uchar flags\n"
                          "element material 1\nproperty float shine\n"
                          "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
                          "element edge 1\nproperty list ushort uint ends\n"
                          "end_header\n";
    Body body(big);
    body.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
    body.put<std::uint8_t>(9);
    body.put<std::uint8_t>(0).put<std::uint8_t>(8);  // empty list
    body.put(0.5f);
    body.put(1.0f).put(2.0f).put(3.0f).put(4.0f).put(5.0f).put(6.0f);
    body.put<std::uint16_t>(2).put<std::uint32_t>(0).put<std::uint32_t>(1);
    CHECK(read_bytes_all(body.after(h)).xyz == std::vector<double>{1, 2, 3, 4, 5, 6});
  }
  SECTION("vertices with a list property of their own") {
    const std::string h = "ply\nformat " + format +
                          " 1.0\n"
                          "element vertex 3\nproperty float x\n"
                          "property list uint8 float64 tags\n"
                          "property float y\nproperty float z\nend_header\n";
    Body body(big);
    body.put(1.0f).put<std::uint8_t>(2).put(7.0).put(8.0).put(2.0f).put(3.0f);
    body.put(4.0f).put<std::uint8_t>(0).put(5.0f).put(6.0f);
    body.put(7.0f).put<std::uint8_t>(1).put(9.0).put(8.0f).put(9.0f);
    CHECK(read_bytes_all(body.after(h)).xyz ==
          std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9});
  }
}

TEST_CASE("ascii ply with lists, blank lines and CRLF line ends", "[io][ply]") {
  const std::string eol = GENERATE(std::string("\n"), std::string("\r\n"));
  std::string text = "ply" + eol + "format ascii 1.0" + eol + "comment faces first" + eol +
                     "element face 2" + eol + "property list uchar int vertex_indices" + eol +
                     "element vertex 3" + eol + "property float x" + eol +
                     "property list uchar float extra" + eol + "property double y" + eol +
                     "property int z" + eol + "element edge 1" + eol +
                     "property int a" + eol + "end_header" + eol;
  text += "3 0 1 2" + eol + "4 0 1 2 3" + eol;
  text += "0.5 2 9 9 -1e3 +7" + eol + eol + "\t1  0   inf -2" + eol + "-0 1 5 nan 3" + eol;
  text += "12" + eol;
  const PointBlock p = read_bytes_all(to_bytes(text));
  REQUIRE(p.size() == 3);
  CHECK(p.xyz[0] == 0.5);
  CHECK(p.xyz[1] == -1000);
  CHECK(p.xyz[2] == 7);
  CHECK(p.xyz[3] == 1);
  CHECK(std::isinf(p.xyz[4]));
  CHECK(p.xyz[5] == -2);
  CHECK(std::signbit(p.xyz[6]));
  CHECK(std::isnan(p.xyz[7]));
  CHECK(p.xyz[8] == 3);
}

TEST_CASE("ascii float values read back as the float they print", "[io][ply]") {
  // 0.1 as float is 0.100000001490116...; parsed as a double it would not be.
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty double y\n"
      "property float z\nend_header\n0.1 0.1 16777217\n";
  const PointBlock p = read_bytes_all(to_bytes(text));
  CHECK(p.xyz[0] == static_cast<double>(0.1f));
  CHECK(p.xyz[1] == 0.1);
  CHECK(p.xyz[2] == 16777216.0);
}

TEST_CASE("block reads of odd sizes give the same points as read_all", "[io][ply]") {
  // One fixed-record binary file, one with a vertex list, one ascii file.
  std::vector<std::vector<std::uint8_t>> files;
  {
    std::string h = "ply\nformat binary_little_endian 1.0\nelement vertex 1000\n"
                    "property double x\nproperty double y\nproperty double z\n"
                    "property float nx\nproperty float ny\nproperty float nz\nend_header\n";
    Body body(false);
    for (int i = 0; i < 1000; ++i) {
      body.put(i * 1.0).put(i * 2.0).put(i * 3.0).put(i * 0.5f).put(-i * 0.5f).put(1.0f);
    }
    files.push_back(body.after(h));
  }
  {
    std::string h = "ply\nformat binary_big_endian 1.0\nelement vertex 1000\n"
                    "property list uchar uchar l\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n";
    Body body(true);
    for (int i = 0; i < 1000; ++i) {
      body.put<std::uint8_t>(i % 3);
      for (int k = 0; k < i % 3; ++k) body.put<std::uint8_t>(1);
      body.put(i * 1.0f).put(i * 2.0f).put(i * 3.0f);
    }
    files.push_back(body.after(h));
  }
  {
    std::string t = "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\n"
                    "property float y\nproperty float z\nend_header\n";
    for (int i = 0; i < 1000; ++i) {
      t += std::to_string(i) + " " + std::to_string(2 * i) + " " + std::to_string(3 * i) + "\n";
    }
    files.push_back(to_bytes(t));
  }
  for (std::size_t f = 0; f < files.size(); ++f) {
    CAPTURE(f);
    const PointBlock all = read_bytes_all(files[f]);
    REQUIRE(all.size() == 1000);
    CHECK(all.xyz[3 * 999 + 2] == 2997);
    for (std::size_t block_size : {std::size_t{1}, std::size_t{7}, std::size_t{333},
                                   std::size_t{999}, std::size_t{5000}}) {
      CAPTURE(block_size);
      auto reader = open_ply_reader_from_bytes(files[f]);
      PointBlock joined, block;
      std::size_t n = 0;
      while ((n = reader->read(block, block_size)) > 0) {
        REQUIRE(n <= block_size);
        REQUIRE(block.size() == n);
        joined.xyz.insert(joined.xyz.end(), block.xyz.begin(), block.xyz.end());
        joined.normals.insert(joined.normals.end(), block.normals.begin(), block.normals.end());
      }
      CHECK(joined.xyz == all.xyz);
      CHECK(joined.normals == all.normals);
    }
  }
}

TEST_CASE("the real bunny scan reads as 40256 points", "[io][ply][data]") {
  const std::string path = std::string(SSPC_SHARED_DATA) + "/bunny-bun000-scan.ply";
  if (!std::filesystem::exists(path)) {
    WARN("skipped: " << path << " is absent");
    return;
  }
  auto reader = open_ply_reader(path);
  CHECK(reader->point_count() == 40256);
  CHECK_FALSE(reader->has_normals());
  const PointBlock p = read_all(*reader);
  REQUIRE(p.size() == 40256);
  // The box the data set documents, to its four decimals.
  double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p.xyz[3 * i + k]);
      hi[k] = std::max(hi[k], p.xyz[3 * i + k]);
    }
  }
  CHECK(lo[0] == Approx(-0.0948).margin(1e-4));
  CHECK(lo[1] == Approx(0.0357).margin(1e-4));
  CHECK(lo[2] == Approx(-0.0587).margin(1e-4));
  CHECK(hi[0] == Approx(0.0610).margin(1e-4));
  CHECK(hi[1] == Approx(0.1879).margin(1e-4));
  CHECK(hi[2] == Approx(0.0587).margin(1e-4));
}

}  // namespace sspc::io
