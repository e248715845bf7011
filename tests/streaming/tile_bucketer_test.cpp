#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "streaming/bucket_file.hpp"
#include "streaming/tile_bucketer.hpp"
#include "tests/streaming/bucket_test_support.hpp"

namespace sspc::streaming {
namespace {

using test::require_error;
using test::TempDir;

BucketingOptions options_for(const std::string& input, const TempDir& tmp, std::uint64_t target,
                             double halo) {
  BucketingOptions o;
  o.input = input;
  o.temp_dir = tmp.file("scratch");
  o.target_points = target;
  o.halo = halo;
  std::filesystem::create_directories(o.temp_dir);
  return o;
}

bool empty_dir(const std::string& path) {
  return std::filesystem::is_empty(path);
}

// Loads every bucket and compares it with the brute-force expectation.
void check_against_oracle(const TileBuckets& buckets, const io::PointBlock& cloud, double halo) {
  const auto expected = test::expected_buckets(buckets.grid(), cloud, halo);
  io::PointBlock got;
  std::vector<std::uint8_t> flags;
  for (std::size_t t = 0; t < buckets.tile_count(); ++t) {
    INFO("tile " << t);
    buckets.load(t, got, flags);
    REQUIRE(got.xyz == expected[t].xyz);
    REQUIRE(got.normals == expected[t].normals);
    REQUIRE(flags == expected[t].flags);
    std::uint64_t own = 0;
    const TileBox box = buckets.tile_box(t);
    for (std::size_t i = 0; i < flags.size(); ++i) {
      if (flags[i] != kOwnPoint) continue;
      ++own;
      for (int a = 0; a < 3; ++a) {
        REQUIRE(got.xyz[3 * i + a] >= box.min[a]);
        REQUIRE(got.xyz[3 * i + a] <= box.max[a]);
      }
    }
    CHECK(buckets.counts(t).own == own);
    CHECK(buckets.counts(t).halo == flags.size() - own);
  }
}

TEST_CASE("bucketing: own points once, halo exactly, NaN dropped, input order", "[streaming][bucketer]") {
  TempDir tmp("bucketer-oracle");
  const io::PointBlock cloud = test::make_cloud(100000, 4.0, 2.5, 42, 997);
  const std::string input = tmp.file("cloud.ply");
  test::write_ply(input, cloud);
  const double halo = 0.05;
  const TileBuckets buckets = bucket_points(options_for(input, tmp, 10000, halo));

  const std::uint64_t nan_points = 100000 / 997;
  CHECK(buckets.dropped_non_finite() == nan_points);
  CHECK(buckets.point_count() == 100000 - nan_points);
  CHECK(buckets.tile_count() >= 8);
  CHECK(buckets.tile_count() <= 12);
  CHECK_FALSE(buckets.has_normals());

  std::uint64_t own = 0, halo_total = 0;
  for (std::size_t t = 0; t < buckets.tile_count(); ++t) {
    own += buckets.counts(t).own;
    halo_total += buckets.counts(t).halo;
  }
  CHECK(own == buckets.point_count());
  CHECK(halo_total > 0);
  check_against_oracle(buckets, test::read_ply(input), halo);
}

TEST_CASE("bucketing: normals travel with their points", "[streaming][bucketer]") {
  TempDir tmp("bucketer-normals");
  const io::PointBlock cloud = test::make_cloud(6000, 1.0, 1.0, 5, 0, true);
  const std::string input = tmp.file("normals.ply");
  test::write_ply(input, cloud);
  const TileBuckets buckets = bucket_points(options_for(input, tmp, 1000, 0.03));
  CHECK(buckets.has_normals());
  CHECK(buckets.tile_count() >= 4);  // 6 wanted
  CHECK(buckets.tile_count() <= 9);
  check_against_oracle(buckets, test::read_ply(input), 0.03);
}

TEST_CASE("bucketing: many tiles and a tiny buffer budget", "[streaming][bucketer]") {
  TempDir tmp("bucketer-many");
  const io::PointBlock cloud = test::make_cloud(20000, 3.0, 3.0, 9, 101);
  const std::string input = tmp.file("many.ply");
  test::write_ply(input, cloud, io::PlyEncoding::Ascii);
  BucketingOptions o = options_for(input, tmp, 50, 0.04);
  o.buffer_budget = 1000;
  const TileBuckets buckets = bucket_points(o);
  CHECK(buckets.tile_count() > BucketWriterSet::kMaxOpenFiles);
  check_against_oracle(buckets, test::read_ply(input), 0.04);
}

TEST_CASE("bucketing: two runs write identical buckets", "[streaming][bucketer]") {
  TempDir tmp("bucketer-determinism");
  const std::string input = tmp.file("det.ply");
  test::write_ply(input, test::make_cloud(30000, 2.0, 1.0, 77, 50));
  const TileBuckets a = bucket_points(options_for(input, tmp, 3000, 0.02));
  const TileBuckets b = bucket_points(options_for(input, tmp, 3000, 0.02));
  REQUIRE(a.directory() != b.directory());
  REQUIRE(a.tile_count() == b.tile_count());
  for (std::size_t t = 0; t < a.tile_count(); ++t)
    REQUIRE(io::test::read_bytes(bucket_path(a.directory(), t)) ==
            io::test::read_bytes(bucket_path(b.directory(), t)));
}

TEST_CASE("bucketing: the bucket directory goes away with its owner", "[streaming][bucketer]") {
  TempDir tmp("bucketer-cleanup");
  const std::string input = tmp.file("c.ply");
  test::write_ply(input, test::make_cloud(5000, 1.0, 1.0, 1));
  const BucketingOptions o = options_for(input, tmp, 500, 0.01);
  std::string directory;
  {
    std::optional<TileBuckets> buckets(bucket_points(o));
    directory = buckets->directory();
    REQUIRE(std::filesystem::is_directory(directory));
    REQUIRE(std::filesystem::exists(bucket_path(directory, 0)));
    TileBuckets moved = std::move(*buckets);
    buckets.reset();  // the moved-from owner must not remove it
    REQUIRE(std::filesystem::is_directory(directory));
  }
  CHECK_FALSE(std::filesystem::exists(directory));
  CHECK(empty_dir(o.temp_dir));
}

TEST_CASE("bucketing: errors leave no bucket directory behind", "[streaming][bucketer]") {
  TempDir tmp("bucketer-errors");
  const std::string input = tmp.file("ok.ply");
  test::write_ply(input, test::make_cloud(3000, 1.0, 1.0, 2));
  const BucketingOptions good = options_for(input, tmp, 500, 0.01);

  SECTION("truncated binary input") {
    std::vector<std::uint8_t> bytes = io::test::read_bytes(input);
    bytes.resize(bytes.size() - 100);
    const std::string cut = tmp.file("cut.ply");
    io::test::write_bytes(cut, bytes);
    BucketingOptions o = good;
    o.input = cut;
    require_error([&] { bucket_points(o); }, ErrorCode::Truncated, "cut.ply");
  }
  SECTION("malformed line in the middle of an ascii input") {
    const std::string ascii = tmp.file("bad.ply");
    test::write_ply(ascii, test::make_cloud(3000, 1.0, 1.0, 2), io::PlyEncoding::Ascii);
    std::ifstream in(ascii);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t at = text.find('\n', text.size() / 2);
    text.insert(at + 1, "1.0 zebra 2.0\n");
    text.erase(text.rfind('\n', text.size() - 2) + 1);  // keep the declared count
    std::ofstream(ascii, std::ios::trunc) << text;
    BucketingOptions o = good;
    o.input = ascii;
    require_error([&] { bucket_points(o); }, ErrorCode::Corrupted, "bad.ply");
  }
  SECTION("missing input") {
    BucketingOptions o = good;
    o.input = tmp.file("absent.ply");
    require_error([&] { bucket_points(o); }, ErrorCode::Io, "absent.ply");
  }
  SECTION("bad options") {
    BucketingOptions o = good;
    o.target_points = 0;
    require_error([&] { bucket_points(o); }, ErrorCode::InvalidArgument, "ok.ply");
    o = good;
    o.halo = -1;
    require_error([&] { bucket_points(o); }, ErrorCode::InvalidArgument, "halo");
    o.halo = std::nan("");
    require_error([&] { bucket_points(o); }, ErrorCode::InvalidArgument, "halo");
  }
  SECTION("one point per tile is still a valid target") {
    BucketingOptions o = good;
    o.target_points = 1;
    const TileBuckets b = bucket_points(o);
    CHECK(b.tile_count() >= 2000);
    CHECK(b.tile_count() <= 4000);
  }
  CHECK(empty_dir(good.temp_dir));

  SECTION("unusable temporary directory") {
    BucketingOptions o = good;
    o.temp_dir = tmp.file("no/such/dir");
    require_error([&] { bucket_points(o); }, ErrorCode::Io, "no/such/dir");
  }
}

TEST_CASE("bucketing: load rejects a tile out of range and a damaged bucket", "[streaming][bucketer]") {
  TempDir tmp("bucketer-load");
  const std::string input = tmp.file("l.ply");
  test::write_ply(input, test::make_cloud(4000, 1.0, 1.0, 8));
  const TileBuckets buckets = bucket_points(options_for(input, tmp, 1000, 0.02));
  io::PointBlock block;
  std::vector<std::uint8_t> flags;
  require_error([&] { buckets.load(buckets.tile_count(), block, flags); }, ErrorCode::InvalidArgument,
                "out of range");
  const std::string path = bucket_path(buckets.directory(), 0);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 1);
  require_error([&] { buckets.load(0, block, flags); }, ErrorCode::Corrupted, "tile-0.bin");
}

TEST_CASE("bucketing: a cloud of only NaN points gives one empty tile", "[streaming][bucketer]") {
  TempDir tmp("bucketer-nan");
  const std::string input = tmp.file("nan.ply");
  test::write_ply(input, test::make_cloud(10, 1.0, 1.0, 3, 1));
  const TileBuckets buckets = bucket_points(options_for(input, tmp, 100, 0.1));
  CHECK(buckets.dropped_non_finite() == 10);
  CHECK(buckets.point_count() == 0);
  REQUIRE(buckets.tile_count() == 1);
  io::PointBlock block;
  std::vector<std::uint8_t> flags;
  buckets.load(0, block, flags);
  CHECK(block.size() == 0);
}

}  // namespace
}  // namespace sspc::streaming
