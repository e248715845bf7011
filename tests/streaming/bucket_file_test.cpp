#include <catch2/catch.hpp>

#include <filesystem>
#include <vector>

#include "streaming/bucket_file.hpp"
#include "tests/streaming/bucket_test_support.hpp"

namespace sspc::streaming {
namespace {

using test::require_error;
using test::TempDir;

using Bases = std::vector<std::array<double, 3>>;

TEST_CASE("bucket file: records are little-endian offsets from the tile base", "[streaming][bucket]") {
  TempDir dir("bucket-layout");
  BucketWriterSet writers(dir.file(""), Bases{{0, 0, 0}, {10, 20, 30}}, true, 1 << 20);
  const double p[3] = {11.0, 18.0, 30.25};
  const float n[3] = {0.25f, 0.5f, -1.0f};
  writers.append(1, BucketKind::Halo, p, n);
  writers.finish();
  CHECK(bucket_record_size(true) == 24);
  CHECK(bucket_record_size(false) == 12);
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
  BucketWriterSet writers(dir.file(""), Bases{base}, true, 1 << 20);
  test::Rng rng(5);
  io::PointBlock written;
  for (int i = 0; i < 5000; ++i) {
    const double p[3] = {base[0] + rng.uniform(-2, 50), base[1] + rng.uniform(-2, 50), base[2] + rng.uniform(0, 30)};
    const float n[3] = {static_cast<float>(rng.uniform(-1, 1)), 0.5f, static_cast<float>(i)};
    writers.append(0, i % 4 == 0 ? BucketKind::Halo : BucketKind::Own, p, n);
    written.xyz.insert(written.xyz.end(), p, p + 3);
    written.normals.insert(written.normals.end(), n, n + 3);
  }
  writers.finish();

  io::PointBlock got;
  got.xyz = {1, 2, 3};
  got.normals = {0, 0, 1};
  read_bucket(bucket_path(dir.file(""), 0, BucketKind::Own), base, true, 3750, got);
  read_bucket(bucket_path(dir.file(""), 0, BucketKind::Halo), base, true, 1250, got);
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
  BucketWriterSet a(big.file(""), bases, false, std::size_t{1} << 30);
  BucketWriterSet b(small.file(""), bases, false, 1);
  CHECK(a.bucket_buffer_bytes() == BucketWriterSet::kMaxBucketBuffer / 12 * 12);
  CHECK(b.bucket_buffer_bytes() == 12);
  test::Rng rng(3);
  for (int i = 0; i < 20000; ++i) {
    const std::size_t t = rng.next() % kTiles;
    const double p[3] = {rng.uniform(0, 1), rng.uniform(0, 1), static_cast<double>(i)};
    const BucketKind kind = (i % 3 == 0) ? BucketKind::Halo : BucketKind::Own;
    a.append(t, kind, p, nullptr);
    b.append(t, kind, p, nullptr);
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
  BucketWriterSet writers(dir.file(""), Bases{base}, false, 1 << 20);
  const double p[3] = {1, 2, 3}, q[3] = {4, 5, 6};
  writers.append(0, BucketKind::Own, p, nullptr);
  writers.append(0, BucketKind::Own, q, nullptr);
  writers.finish();
  const std::string path = bucket_path(dir.file(""), 0, BucketKind::Own);
  io::PointBlock block;
  read_bucket(path, base, false, 2, block);
  CHECK(block.xyz == std::vector<double>{1, 2, 3, 4, 5, 6});
  CHECK_FALSE(block.has_normals());

  block.clear();
  require_error([&] { read_bucket(path, base, false, 3, block); }, ErrorCode::Corrupted, path);
  require_error([&] { read_bucket(path, base, false, 1, block); }, ErrorCode::Corrupted, "24 bytes");
  require_error([&] { read_bucket(path, base, true, 2, block); }, ErrorCode::Corrupted, path);
  // A block holding points without normals cannot take points with them.
  block.xyz = {0, 0, 0};
  require_error([&] { read_bucket(path, base, true, 1, block); }, ErrorCode::InvalidArgument, path);

  // No file is an empty bucket, and only that.
  const std::string absent = bucket_path(dir.file(""), 0, BucketKind::Halo);
  block.clear();
  read_bucket(absent, base, false, 0, block);
  CHECK(block.size() == 0);
  require_error([&] { read_bucket(absent, base, false, 1, block); }, ErrorCode::Corrupted, "tile-0-halo.bin");

  // A file cut inside a record.
  std::vector<std::uint8_t> bytes = io::test::read_bytes(path);
  bytes.resize(bytes.size() - 5);
  io::test::write_bytes(path, bytes);
  require_error([&] { read_bucket(path, base, false, 2, block); }, ErrorCode::Corrupted, "19 bytes");
}

}  // namespace
}  // namespace sspc::streaming
