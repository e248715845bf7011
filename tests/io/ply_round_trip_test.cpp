// PlyWriter -> PLY reader round trips: every encoding and precision, with
// and without normals, values compared bit for bit.
#include <cmath>
#include <cstring>
#include <limits>

#include "io/ply_reader.hpp"
#include "io/ply_writer.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

using test::Rng;
using test::TempDir;

// Points that stress number printing: tiny, huge, subnormal, negative zero,
// values with no short decimal form.
PointBlock awkward_points(std::size_t n, bool normals, std::uint64_t seed) {
  Rng rng(seed);
  PointBlock block;
  const double specials[] = {0.1, -0.0, 1e-30, 1.0e30, 5e-324, 1.17549435e-38,
                             3.4028234663852886e38, -123456.789, 1.0 / 3.0};
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double v = (i < 3) ? specials[3 * i + k] : rng.uniform(-1e3, 1e3);
      block.xyz.push_back(v);
      if (normals) block.normals.push_back(static_cast<float>(rng.uniform(-1, 1)));
    }
  }
  return block;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Index of the first value that differs bit for bit, or -1.
long first_difference(const PointBlock& expected, const PointBlock& actual,
                      bool double_precision) {
  for (std::size_t i = 0; i < expected.xyz.size(); ++i) {
    const double e = double_precision
                         ? expected.xyz[i]
                         : static_cast<double>(static_cast<float>(expected.xyz[i]));
    if (!same_bits(e, actual.xyz[i])) return static_cast<long>(i);
  }
  return -1;
}

void require_equal(const PointBlock& expected, const PointBlock& actual,
                   bool double_precision) {
  REQUIRE(actual.xyz.size() == expected.xyz.size());
  REQUIRE(actual.normals.size() == expected.normals.size());
  CHECK(first_difference(expected, actual, double_precision) == -1);
  long normal_difference = -1;
  for (std::size_t i = 0; i < expected.normals.size() && normal_difference < 0; ++i) {
    if (!same_bits(expected.normals[i], actual.normals[i])) {
      normal_difference = static_cast<long>(i);
    }
  }
  CHECK(normal_difference == -1);
}

void write_ply(const std::string& path, const PointBlock& points,
               PlyWriterOptions options) {
  PlyWriter writer(path, points.size(), options);
  // Two blocks, so the writer's block handling is exercised too.
  PointBlock first, second;
  const std::size_t half = points.size() / 2;
  first.xyz.assign(points.xyz.begin(), points.xyz.begin() + 3 * half);
  second.xyz.assign(points.xyz.begin() + 3 * half, points.xyz.end());
  if (points.has_normals()) {
    first.normals.assign(points.normals.begin(), points.normals.begin() + 3 * half);
    second.normals.assign(points.normals.begin() + 3 * half, points.normals.end());
  }
  writer.write(first);
  writer.write(second);
  writer.commit();
}

}  // namespace

TEST_CASE("ply round trip is exact for every encoding and precision", "[io][ply]") {
  TempDir dir("ply-round-trip");
  const auto encoding = GENERATE(PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian,
                                 PlyEncoding::BinaryBigEndian);
  const bool double_precision = GENERATE(false, true);
  const bool normals = GENERATE(false, true);
  CAPTURE(static_cast<int>(encoding), double_precision, normals);

  const PointBlock points = awkward_points(257, normals, 42);
  const std::string path = dir.file("cloud.ply");
  write_ply(path, points, {encoding, normals, double_precision});

  auto reader = open_ply_reader(path);
  CHECK(reader->path() == path);
  CHECK(reader->point_count() == 257);
  CHECK(reader->has_normals() == normals);
  require_equal(points, read_all(*reader), double_precision);
  PointBlock after;
  CHECK(reader->read(after, 10) == 0);
}

TEST_CASE("ply round trip passes NaN and infinities through", "[io][ply]") {
  TempDir dir("ply-nan");
  const auto encoding = GENERATE(PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian);
  const bool double_precision = GENERATE(false, true);
  const double inf = std::numeric_limits<double>::infinity();
  PointBlock points;
  points.xyz = {std::nan(""), inf, -inf, 1, 2, 3};
  const std::string path = dir.file("nan.ply");
  write_ply(path, points, {encoding, false, double_precision});
  const PointBlock back = read_all(*open_ply_reader(path));
  REQUIRE(back.size() == 2);
  CHECK(std::isnan(back.xyz[0]));
  CHECK(back.xyz[1] == inf);
  CHECK(back.xyz[2] == -inf);
  CHECK(back.xyz[5] == 3);
}

TEST_CASE("ply round trip of an empty cloud", "[io][ply]") {
  TempDir dir("ply-empty");
  const auto encoding = GENERATE(PlyEncoding::Ascii, PlyEncoding::BinaryBigEndian);
  const std::string path = dir.file("empty.ply");
  PlyWriter writer(path, 0, {encoding, true, false});
  writer.commit();
  auto reader = open_ply_reader(path);
  CHECK(reader->point_count() == 0);
  CHECK(reader->has_normals());
  PointBlock block;
  CHECK(reader->read(block, 100) == 0);
  CHECK(block.size() == 0);
}

TEST_CASE("ply round trip across many read chunks", "[io][ply]") {
  // More points than one 4 MiB chunk of the bulk path and more ascii text
  // than one 1 MiB read buffer.
  TempDir dir("ply-large");
  const auto encoding = GENERATE(PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian,
                                 PlyEncoding::BinaryBigEndian);
  const std::size_t n = encoding == PlyEncoding::Ascii ? 60000 : 400000;
  Rng rng(7);
  PointBlock points;
  for (std::size_t i = 0; i < 3 * n; ++i) points.xyz.push_back(rng.uniform(-10, 10));
  const std::string path = dir.file("large.ply");
  write_ply(path, points, {encoding, false, false});
  require_equal(points, read_all(*open_ply_reader(path)), false);
}

}  // namespace sspc::io
