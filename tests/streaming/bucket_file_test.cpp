#include <catch2/catch.hpp>

#include <filesystem>
#include <vector>

#include "streaming/bucket_file.hpp"
#include "tests/streaming/bucket_test_support.hpp"

namespace sspc::streaming {
namespace {

using test::require_error;
using test::TempDir;

TEST_CASE("bucket file: records are little-endian with the documented layout", "[streaming][bucket]") {
  TempDir dir("bucket-layout");
  BucketWriterSet writers(dir.file(""), 2, true, 1 << 20);
  const double p[3] = {1.0, -2.0, 0.5};
  const float n[3] = {0.25f, 0.5f, -1.0f};
  writers.append(1, p, n, kHaloPoint);
  writers.finish();
  const std::vector<std::uint8_t> bytes = io::test::read_bytes(bucket_path(dir.file(""), 1));
  REQUIRE(bytes.size() == bucket_record_size(true));
  CHECK(bucket_record_size(true) == 37);
  CHECK(bucket_record_size(false) == 25);
  // 1.0 as f64 LE: 00 .. 00 f0 3f
  CHECK(bytes[6] == 0xf0);
  CHECK(bytes[7] == 0x3f);
  CHECK(bytes[24] == kHaloPoint);
  // 0.25f as f32 LE: 00 00 80 3e
  CHECK(bytes[27] == 0x80);
  CHECK(bytes[28] == 0x3e);
  CHECK_FALSE(std::filesystem::exists(bucket_path(dir.file(""), 0)));
}

TEST_CASE("bucket file: tiny budget and many tiles give the same files", "[streaming][bucket]") {
  constexpr std::size_t kTiles = 300;  // more than kMaxOpenFiles
  TempDir big("bucket-big"), small("bucket-small");
  BucketWriterSet a(big.file(""), kTiles, false, std::size_t{1} << 30);
  BucketWriterSet b(small.file(""), kTiles, false, 1);
  CHECK(a.tile_buffer_bytes() == BucketWriterSet::kMaxTileBuffer / 25 * 25);
  CHECK(b.tile_buffer_bytes() == 25);
  test::Rng rng(3);
  for (int i = 0; i < 20000; ++i) {
    const std::size_t t = rng.next() % kTiles;
    const double p[3] = {rng.uniform(0, 1), rng.uniform(0, 1), static_cast<double>(i)};
    const std::uint8_t flag = (i % 3 == 0) ? kHaloPoint : kOwnPoint;
    a.append(t, p, nullptr, flag);
    b.append(t, p, nullptr, flag);
  }
  a.finish();
  b.finish();
  for (std::size_t t = 0; t < kTiles; ++t) {
    const auto x = io::test::read_bytes(bucket_path(big.file(""), t));
    REQUIRE(!x.empty());
    REQUIRE(x == io::test::read_bytes(bucket_path(small.file(""), t)));
  }
}

TEST_CASE("bucket file: reading back checks size and flags", "[streaming][bucket]") {
  TempDir dir("bucket-read");
  BucketWriterSet writers(dir.file(""), 1, false, 1 << 20);
  const double p[3] = {1, 2, 3}, q[3] = {4, 5, 6};
  writers.append(0, p, nullptr, kOwnPoint);
  writers.append(0, q, nullptr, kHaloPoint);
  writers.finish();
  const std::string path = bucket_path(dir.file(""), 0);
  io::PointBlock block;
  std::vector<std::uint8_t> flags;
  read_bucket(path, false, 2, block, flags);
  CHECK(block.xyz == std::vector<double>{1, 2, 3, 4, 5, 6});
  CHECK(flags == std::vector<std::uint8_t>{kOwnPoint, kHaloPoint});
  CHECK_FALSE(block.has_normals());

  require_error([&] { read_bucket(path, false, 3, block, flags); }, ErrorCode::Corrupted, path);
  require_error([&] { read_bucket(path, true, 2, block, flags); }, ErrorCode::Corrupted, path);
  read_bucket(bucket_path(dir.file(""), 9), false, 0, block, flags);
  CHECK(block.size() == 0);
  require_error([&] { read_bucket(bucket_path(dir.file(""), 9), false, 1, block, flags); }, ErrorCode::Io,
                "tile-9.bin");

  std::vector<std::uint8_t> bytes = io::test::read_bytes(path);
  bytes[25 + 24] = 7;
  io::test::write_bytes(path, bytes);
  require_error([&] { read_bucket(path, false, 2, block, flags); }, ErrorCode::Corrupted, "record 1");
}

}  // namespace
}  // namespace sspc::streaming
