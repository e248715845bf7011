#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "streaming/bucket_file.hpp"
#include "tests/streaming/bucket_test_support.hpp"

namespace sspc::streaming {
namespace {

using test::require_error;
using test::TempDir;

using Bases = std::vector<std::array<double, 3>>;

// One point, with its normal when `n` is not null, as a block to append.
io::PointBlock one_point(const double* p, const float* n) {
  io::PointBlock b;
  b.xyz.assign(p, p + 3);
  if (n != nullptr) b.normals.assign(n, n + 3);
  return b;
}

TEST_CASE("bucket file: records are little-endian offsets from the tile base", "[streaming][bucket]") {
  TempDir dir("bucket-layout");
  BucketWriterSet writers(dir.file(""), Bases{{0, 0, 0}, {10, 20, 30}}, BucketLayout{true, {}}, 1 << 20);
  const double p[3] = {11.0, 18.0, 30.25};
  const float n[3] = {0.25f, 0.5f, -1.0f};
  writers.append(1, BucketKind::Halo, one_point(p, n), 0);
  writers.finish();
  CHECK(BucketLayout{true, {}}.record_size() == 24);
  CHECK(BucketLayout{false, {}}.record_size() == 12);
  CHECK(bucket_path("d", 7, BucketKind::Own) == "d/tile-7-own.bin");
  CHECK(bucket_path("d", 7, BucketKind::Halo) == "d/tile-7-halo.bin");
  const std::vector<std::uint8_t> bytes = io::test::read_bytes(bucket_path(dir.file(""), 1, BucketKind::Halo));
  // 1.0f, -2.0f, 0.25f, 0.25f, 0.5f, -1.0f as f32 LE
  const std::vector<std::uint8_t> expected = {0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0xc0,
                                              0x00, 0x00, 0x80, 0x3e, 0x00, 0x00, 0x80, 0x3e,
                                              0x00, 0x00, 0x00, 0x3f, 0x00, 0x00, 0x80, 0xbf};
  CHECK(bytes == expected);
  CHECK_FALSE(std::filesystem::exists(bucket_path(dir.file(""), 1, BucketKind::Own)));
  CHECK_FALSE(std::filesystem::exists(bucket_path(dir.file(""), 0, BucketKind::Halo)));
}

TEST_CASE("bucket file: points and normals come back about their base, appended", "[streaming][bucket]") {
  TempDir dir("bucket-roundtrip");
  const std::array<double, 3> base{651234.5, 6861234.25, 42.0};  // projected coordinates
  BucketWriterSet writers(dir.file(""), Bases{base}, BucketLayout{true, {}}, 1 << 20);
  test::Rng rng(5);
  io::PointBlock written;
  for (int i = 0; i < 5000; ++i) {
    const double p[3] = {base[0] + rng.uniform(-2, 50), base[1] + rng.uniform(-2, 50), base[2] + rng.uniform(0, 30)};
    const float n[3] = {static_cast<float>(rng.uniform(-1, 1)), 0.5f, static_cast<float>(i)};
    writers.append(0, i % 4 == 0 ? BucketKind::Halo : BucketKind::Own, one_point(p, n), 0);
    written.xyz.insert(written.xyz.end(), p, p + 3);
    written.normals.insert(written.normals.end(), n, n + 3);
  }
  writers.finish();

  io::PointBlock got;
  got.xyz = {1, 2, 3};
  got.normals = {0, 0, 1};
  read_bucket(bucket_path(dir.file(""), 0, BucketKind::Own), base, BucketLayout{true, {}}, 3750, got);
  read_bucket(bucket_path(dir.file(""), 0, BucketKind::Halo), base, BucketLayout{true, {}}, 1250, got);
  REQUIRE(got.size() == 5001);
  CHECK(got.xyz[0] == 1);  // appended after what was there
  CHECK(got.normals[2] == 1);
  std::size_t own_at = 1, halo_at = 1 + 3750;
  for (std::size_t i = 0; i < written.size(); ++i) {
    const std::size_t at = i % 4 == 0 ? halo_at++ : own_at++;
    std::vector<double> stored;
    test::append_stored(stored, &written.xyz[3 * i], base);
    for (int a = 0; a < 3; ++a) {
      REQUIRE(got.xyz[3 * at + a] == stored[a]);
      REQUIRE(std::abs(got.xyz[3 * at + a] - written.xyz[3 * i + a]) <= 4e-6);  // float at 50 m
      REQUIRE(got.normals[3 * at + a] == written.normals[3 * i + a]);
    }
  }
}

TEST_CASE("bucket file: tiny budget and many tiles give the same files", "[streaming][bucket]") {
  constexpr std::size_t kTiles = 300;  // 600 buckets, more than kMaxOpenFiles
  TempDir big("bucket-big"), small("bucket-small");
  Bases bases(kTiles);
  for (std::size_t t = 0; t < kTiles; ++t) bases[t] = {static_cast<double>(t), 0.5, -1};
  BucketWriterSet a(big.file(""), bases, BucketLayout{false, {}}, std::size_t{1} << 30);
  BucketWriterSet b(small.file(""), bases, BucketLayout{false, {}}, 1);
  CHECK(a.bucket_buffer_bytes() == BucketWriterSet::kMaxBucketBuffer / 12 * 12);
  CHECK(b.bucket_buffer_bytes() == 12);
  test::Rng rng(3);
  for (int i = 0; i < 20000; ++i) {
    const std::size_t t = rng.next() % kTiles;
    const double p[3] = {rng.uniform(0, 1), rng.uniform(0, 1), static_cast<double>(i)};
    const BucketKind kind = (i % 3 == 0) ? BucketKind::Halo : BucketKind::Own;
    a.append(t, kind, one_point(p, nullptr), 0);
    b.append(t, kind, one_point(p, nullptr), 0);
  }
  a.finish();
  b.finish();
  for (std::size_t t = 0; t < kTiles; ++t)
    for (BucketKind kind : {BucketKind::Own, BucketKind::Halo}) {
      const auto x = io::test::read_bytes(bucket_path(big.file(""), t, kind));
      REQUIRE(!x.empty());
      REQUIRE(x == io::test::read_bytes(bucket_path(small.file(""), t, kind)));
    }
}

TEST_CASE("bucket file: reading back checks the size against the records", "[streaming][bucket]") {
  TempDir dir("bucket-read");
  const std::array<double, 3> base{1, 1, 1};
  BucketWriterSet writers(dir.file(""), Bases{base}, BucketLayout{false, {}}, 1 << 20);
  const double p[3] = {1, 2, 3}, q[3] = {4, 5, 6};
  writers.append(0, BucketKind::Own, one_point(p, nullptr), 0);
  writers.append(0, BucketKind::Own, one_point(q, nullptr), 0);
  writers.finish();
  const std::string path = bucket_path(dir.file(""), 0, BucketKind::Own);
  io::PointBlock block;
  read_bucket(path, base, BucketLayout{false, {}}, 2, block);
  CHECK(block.xyz == std::vector<double>{1, 2, 3, 4, 5, 6});
  CHECK_FALSE(block.has_normals());

  block.clear();
  require_error([&] { read_bucket(path, base, BucketLayout{false, {}}, 3, block); }, ErrorCode::Corrupted, path);
  require_error([&] { read_bucket(path, base, BucketLayout{false, {}}, 1, block); }, ErrorCode::Corrupted, "24 bytes");
  require_error([&] { read_bucket(path, base, BucketLayout{true, {}}, 2, block); }, ErrorCode::Corrupted, path);
  // A block holding points without normals cannot take points with them.
  block.xyz = {0, 0, 0};
  require_error([&] { read_bucket(path, base, BucketLayout{true, {}}, 1, block); }, ErrorCode::InvalidArgument, path);

  // No file is an empty bucket, and only that.
  const std::string absent = bucket_path(dir.file(""), 0, BucketKind::Halo);
  block.clear();
  read_bucket(absent, base, BucketLayout{false, {}}, 0, block);
  CHECK(block.size() == 0);
  require_error([&] { read_bucket(absent, base, BucketLayout{false, {}}, 1, block); }, ErrorCode::Corrupted, "tile-0-halo.bin");

  // A file cut inside a record.
  std::vector<std::uint8_t> bytes = io::test::read_bytes(path);
  bytes.resize(bytes.size() - 5);
  io::test::write_bytes(path, bytes);
  require_error([&] { read_bucket(path, base, BucketLayout{false, {}}, 2, block); }, ErrorCode::Corrupted, "19 bytes");
}


TEST_CASE("bucket file: attributes come back in their own types, after the normals", "[streaming][bucket]") {
  TempDir dir("bucket-attributes");
  const std::array<double, 3> base{10, 20, 30};
  const std::vector<io::AttributeField> fields{io::make_attribute_field("intensity", io::ScalarType::U16),
                                               io::make_attribute_field("gps_time", io::ScalarType::F64),
                                               io::make_attribute_field("classification", io::ScalarType::U8)};
  const BucketLayout layout{true, fields};
  CHECK(layout.record_size() == 24 + 2 + 8 + 1);
  io::PointBlock written;
  written.set_attribute_fields(fields);
  BucketWriterSet writers(dir.file(""), Bases{base}, layout, 1 << 20);
  for (int i = 0; i < 300; ++i) {
    written.xyz.insert(written.xyz.end(), {10.5 + i, 20.25, 30.0 + i % 7});
    written.normals.insert(written.normals.end(), {0, 0, 1});
    written.attributes.resize(written.attributes.size() + 1);
    written.attributes.set(0, i, 65535 - i);
    written.attributes.set(1, i, 331234567.123456 + i * 1e-5);
    written.attributes.set(2, i, i % 19);
    writers.append(0, BucketKind::Own, written, i);
  }
  writers.finish();
  io::PointBlock got;
  got.set_attribute_fields(fields);
  read_bucket(bucket_path(dir.file(""), 0, BucketKind::Own), base, layout, 300, got);
  REQUIRE(got.size() == 300);
  for (std::size_t f = 0; f < fields.size(); ++f) CHECK(std::ranges::equal(got.attributes.column(f), written.attributes.column(f)));
  io::PointBlock other;
  require_error([&] { read_bucket(bucket_path(dir.file(""), 0, BucketKind::Own), base, layout, 300, other); },
                ErrorCode::InvalidArgument, "other attributes");
}

}  // namespace
TEST_CASE("bucket file: parts written by several writers read back, in part order, as one bucket",
          "[streaming][bucket]") {
  TempDir dir("bucket-parts");
  const std::array<double, 3> base{100, 200, 0};
  CHECK(bucket_part_path("d", 7, BucketKind::Own, 2) == "d/tile-7-own.2.bin");
  CHECK(bucket_part_path("d", 7, BucketKind::Halo, 0) == "d/tile-7-halo.0.bin");
  // Parts 0 and 2 hold points of tile 0; part 1 none (no file).
  test::Rng rng(3);
  io::PointBlock written;
  for (int part : {0, 1, 2}) {
    BucketWriterSet writers(dir.file(""), Bases{base}, BucketLayout{false, {}}, 1 << 16, part);
    for (int i = 0; part != 1 && i < 700 + 100 * part; ++i) {
      const double p[3] = {base[0] + rng.uniform(0, 9), base[1] + rng.uniform(0, 9), rng.uniform(0, 3)};
      writers.append(0, BucketKind::Own, one_point(p, nullptr), 0);
      written.xyz.insert(written.xyz.end(), p, p + 3);
    }
    writers.finish();
  }
  CHECK_FALSE(std::filesystem::exists(bucket_part_path(dir.file(""), 0, BucketKind::Own, 1)));
  CHECK_FALSE(std::filesystem::exists(bucket_path(dir.file(""), 0, BucketKind::Own)));
  io::PointBlock got;
  read_bucket_parts(dir.file(""), 0, BucketKind::Own, 3, base, BucketLayout{false, {}}, 1600, got);
  REQUIRE(got.size() == 1600);
  for (std::size_t i = 0; i < got.xyz.size(); ++i) REQUIRE(std::abs(got.xyz[i] - written.xyz[i]) < 1e-5);
  // An empty bucket has no part; counts that disagree with the parts are refused.
  io::PointBlock none;
  read_bucket_parts(dir.file(""), 0, BucketKind::Halo, 3, base, BucketLayout{false, {}}, 0, none);
  CHECK(none.size() == 0);
  require_error([&] { read_bucket_parts(dir.file(""), 0, BucketKind::Own, 3, base, BucketLayout{false, {}}, 1601, none); },
                ErrorCode::Corrupted, "parts hold 1600 records");
  require_error([&] { read_bucket_parts(dir.file(""), 0, BucketKind::Own, 3, base, BucketLayout{false, {}}, 1000, none); },
                ErrorCode::Corrupted, "tile-0-own.2.bin");
  // Fewer parts than were written: the last is not read.
  require_error([&] { read_bucket_parts(dir.file(""), 0, BucketKind::Own, 2, base, BucketLayout{false, {}}, 1600, none); },
                ErrorCode::Corrupted, "parts hold 700 records");
}

}  // namespace sspc::streaming
