#include <catch2/catch.hpp>
#include <tbb/task_arena.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "streaming/bucket_file.hpp"
#include "streaming/coordinate_sample.hpp"
#include "streaming/tile_bucketer.hpp"
#include "tests/streaming/bucket_test_support.hpp"
#include "tests/streaming/shuffled_points.hpp"

namespace sspc::streaming {
namespace {

using test::require_error;
using test::TempDir;

BucketingOptions options_for(const std::string& input, const TempDir& tmp, std::uint64_t target,
                             double halo) {
  BucketingOptions o;
  o.inputs = {input};
  o.temp_dir = tmp.file("scratch");
  o.target_points = target;
  o.halo_for = [halo](const PointProbe&) { return halo; };
  std::filesystem::create_directories(o.temp_dir);
  return o;
}

bool empty_dir(const std::string& path) {
  return std::filesystem::is_empty(path);
}

// Loads every tile and compares it with the brute-force expectation.
void check_against_oracle(const TileBuckets& buckets, const io::PointBlock& cloud, double halo) {
  const auto expected = test::expected_tiles(buckets.layout(), cloud, halo);
  io::PointBlock got;
  std::uint64_t own = 0;
  for (std::size_t t = 0; t < buckets.tile_count(); ++t) {
    INFO("tile " << t);
    buckets.load(t, got);
    REQUIRE(got.xyz == expected[t].points.xyz);
    REQUIRE(got.normals == expected[t].points.normals);
    CHECK(buckets.counts(t).own == expected[t].own);
    CHECK(buckets.counts(t).halo == got.size() - expected[t].own);
    own += buckets.counts(t).own;
  }
  CHECK(own == buckets.point_count());  // the oracle gave each point one owner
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
  CHECK(buckets.tile_count() >= 10);
  CHECK(buckets.tile_count() <= 20);
  CHECK_FALSE(buckets.has_normals());
  CHECK(buckets.halo() == halo);
  std::uint64_t halo_total = 0;
  for (std::size_t t = 0; t < buckets.tile_count(); ++t) halo_total += buckets.counts(t).halo;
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
  CHECK(buckets.tile_count() >= 6);
  check_against_oracle(buckets, test::read_ply(input), 0.03);
}

TEST_CASE("bucketing: a dense spot gives tiles within the target", "[streaming][bucketer]") {
  TempDir tmp("bucketer-spot");
  io::PointBlock cloud = test::make_cloud(20000, 50, 50, 13);
  test::add_dense_spot(cloud, 20000, 10, 40, 0.3, 14);
  const std::string input = tmp.file("spot.ply");
  test::write_ply(input, cloud);
  const TileBuckets buckets = bucket_points(options_for(input, tmp, 2000, 0.1));
  for (std::size_t t = 0; t < buckets.tile_count(); ++t) {
    INFO("tile " << t << " holds " << buckets.counts(t).own);
    CHECK((buckets.counts(t).own <= 2000 || test::single_cell(buckets.layout().cell_rect(t))));
  }
  check_against_oracle(buckets, cloud, 0.1);
}

TEST_CASE("bucketing: many tiles and a tiny buffer budget", "[streaming][bucketer]") {
  TempDir tmp("bucketer-many");
  const io::PointBlock cloud = test::make_cloud(20000, 3.0, 3.0, 9, 101);
  const std::string input = tmp.file("many.ply");
  test::write_ply(input, cloud, io::PlyEncoding::Ascii);
  BucketingOptions o = options_for(input, tmp, 50, 0.004);
  o.buffer_budget = 1000;
  const TileBuckets buckets = bucket_points(o);
  CHECK(buckets.tile_count() > BucketWriterSet::kMaxOpenFiles);
  check_against_oracle(buckets, test::read_ply(input), 0.004);
}

namespace {

// What a coordinate sample of `budget` keeps of `cloud`'s finite points.
CoordinateSample finite_sample(const io::PointBlock& cloud, std::size_t budget) {
  CoordinateSample s(budget);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (test::finite_point(&cloud.xyz[3 * i])) s.offer(&cloud.xyz[3 * i], coordinate_hash(&cloud.xyz[3 * i]));
  return s;
}

}  // namespace

TEST_CASE("bucketing: the probe is a coordinate sample of the finite points, the halo its function's",
          "[streaming][bucketer]") {
  TempDir tmp("bucketer-probe");
  const io::PointBlock cloud = test::make_cloud(5000, 2.0, 2.0, 31, 7, true);
  const std::string input = tmp.file("probe.ply");
  test::write_ply(input, cloud);
  BucketingOptions o = options_for(input, tmp, 800, 0);
  o.probe_points = 1000;
  int calls = 0;
  PointProbe probe;
  o.halo_for = [&](const PointProbe& given) {
    ++calls;
    probe = given;
    return 0.04;
  };
  const TileBuckets buckets = bucket_points(o);
  CHECK(calls == 1);
  CHECK(buckets.halo() == 0.04);
  const CoordinateSample expected = finite_sample(cloud, 1000);
  CHECK(expected.level() == 3);  // 4,286 finite points, 1,000 at most: an eighth
  CHECK(probe.kept_fraction == 1.0 / 8);
  CHECK(probe.points.xyz == expected.points().xyz);
  CHECK(probe.points.normals.empty());  // coordinates are what the halo is chosen from
  check_against_oracle(buckets, cloud, 0.04);

  o.probe_points = 100000;  // more than there are: all of them
  bucket_points(o);
  CHECK(probe.kept_fraction == 1);
  CHECK(probe.points.size() == finite_sample(cloud, cloud.size()).size());
  CHECK(probe.points.xyz == finite_sample(cloud, cloud.size()).points().xyz);
}

TEST_CASE("bucketing: a cloud that outgrows one tile after several blocks samples the points it held too",
          "[streaming][bucketer]") {
  // More points than one read block, and a tile target past that block: the
  // first block is held as the one tile's points, then the second shows
  // the cloud needs tiles, and the held points go to the probe.
  TempDir tmp("bucketer-probe-resident");
  const io::PointBlock cloud = test::make_cloud(150000, 2.0, 2.0, 33, 11, true);
  const std::string input = tmp.file("probe.ply");
  test::write_ply(input, cloud);
  BucketingOptions o = options_for(input, tmp, 100000, 0);
  PointProbe probe;
  o.halo_for = [&](const PointProbe& given) {
    probe = given;
    return 0.04;
  };
  for (std::size_t wanted : {std::size_t{1000}, std::size_t{70000}}) {
    o.probe_points = wanted;
    const TileBuckets buckets = bucket_points(o);
    CHECK(buckets.tile_count() > 1);
    const CoordinateSample expected = finite_sample(cloud, wanted);
    CHECK(probe.kept_fraction == expected.kept_fraction());
    CHECK(probe.points.xyz == expected.points().xyz);
  }
}

namespace {

CoordinateSample sample_of(const io::PointBlock& b, std::size_t first, std::size_t last, std::size_t budget) {
  CoordinateSample s(budget);
  for (std::size_t i = first; i < last; ++i) s.offer(&b.xyz[3 * i], coordinate_hash(&b.xyz[3 * i]));
  return s;
}

}  // namespace

TEST_CASE("a coordinate sample follows from the point set: any order, any cut", "[streaming][bucketer][order]") {
  const io::PointBlock cloud = test::make_cloud(20000, 4.0, 3.0, 5);
  const io::PointBlock other = sspc::test::shuffled(cloud, 0, cloud.size(), 17);
  const CoordinateSample a = sample_of(cloud, 0, cloud.size(), 1500);
  const CoordinateSample b = sample_of(other, 0, other.size(), 1500);
  // 20,000 points into 1,500: four halvings (1,250 expected).
  CHECK(a.level() == 4);
  CHECK(a.kept_fraction() == 1.0 / 16);
  CHECK(a.size() <= 1500);
  CHECK(a.size() > 1000);
  CHECK(a.points().xyz == b.points().xyz);
  // Three shares of unequal size, each sampled alone, then merged.
  CoordinateSample merged = sample_of(other, 0, 2000, 1500);
  merged.merge(sample_of(other, 2000, 15000, 1500));
  merged.merge(sample_of(other, 15000, other.size(), 1500));
  CHECK(merged.level() == a.level());
  CHECK(merged.points().xyz == a.points().xyz);
  // A set within the budget is kept whole.
  const CoordinateSample whole = sample_of(cloud, 0, cloud.size(), cloud.size());
  CHECK(whole.level() == 0);
  CHECK(whole.size() == cloud.size());
}

TEST_CASE("bucketing: the probe and the grid are the same for a shuffled input and for the input in three files",
          "[streaming][bucketer][order]") {
  test::TempDir tmp("bucketer-order");
  std::filesystem::create_directories(tmp.file("scratch"));
  const io::PointBlock cloud = test::make_cloud(30000, 3.0, 2.0, 41);
  const io::PointBlock other = sspc::test::shuffled(cloud, 0, cloud.size(), 3);
  test::write_ply(tmp.file("a.ply"), cloud);
  test::write_ply(tmp.file("b.ply"), other);
  const std::size_t cuts[] = {0, 7000, 19000, other.size()};
  std::vector<std::string> thirds;
  for (int k = 0; k < 3; ++k) {
    io::PointBlock part;
    for (std::size_t i = cuts[k]; i < cuts[k + 1]; ++i) part.append(other, i);
    thirds.push_back(tmp.file("third" + std::to_string(k) + ".ply"));
    test::write_ply(thirds.back(), part);
  }
  struct Seen {
    std::vector<double> probe;
    double fraction = 0;
    std::vector<TileBox> boxes;
  };
  const auto bucket = [&](const std::vector<std::string>& inputs) {
    BucketingOptions o;
    o.inputs = inputs;
    o.temp_dir = tmp.file("scratch");
    o.target_points = 4000;
    o.probe_points = 5000;
    Seen seen;
    o.halo_for = [&](const PointProbe& p) {
      seen.probe = p.points.xyz;
      seen.fraction = p.kept_fraction;
      // A halo that follows the probe, so the grid would show another one.
      return 0.02 + 1e-3 * p.points.xyz[0];
    };
    const TileBuckets buckets = bucket_points(o);
    for (std::size_t t = 0; t < buckets.tile_count(); ++t) seen.boxes.push_back(buckets.tile_box(t));
    return seen;
  };
  const Seen a = bucket({tmp.file("a.ply")});
  CHECK(a.fraction == 1.0 / 8);
  CHECK(a.probe.size() / 3 <= 5000);
  CHECK(a.boxes.size() > 1);
  for (const Seen& s : {bucket({tmp.file("b.ply")}), bucket(thirds)}) {
    CHECK(s.fraction == a.fraction);
    CHECK(s.probe == a.probe);
    REQUIRE(s.boxes.size() == a.boxes.size());
    for (std::size_t t = 0; t < a.boxes.size(); ++t) {
      CHECK(s.boxes[t].min == a.boxes[t].min);
      CHECK(s.boxes[t].max == a.boxes[t].max);
    }
  }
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
    for (BucketKind kind : {BucketKind::Own, BucketKind::Halo})
      REQUIRE(io::test::read_bytes(bucket_path(a.directory(), t, kind)) ==
              io::test::read_bytes(bucket_path(b.directory(), t, kind)));
}

TEST_CASE("bucketing: 1, 2 and 4 threads write the same buckets, those of the oracle", "[streaming][bucketer]") {
  TempDir tmp("bucketer-threads");
  const std::string input = tmp.file("threads.ply");
  // Several of the reads' blocks, so they are in flight together.
  const io::PointBlock cloud = test::make_cloud(300000, 4.0, 2.0, 31, 100);
  test::write_ply(input, cloud);
  const auto on_threads = [&](int threads) {
    tbb::task_arena arena(threads);
    return arena.execute([&] { return bucket_points(options_for(input, tmp, 40000, 0.05)); });
  };
  const TileBuckets one = on_threads(1);
  REQUIRE(one.tile_count() > 4);
  check_against_oracle(one, cloud, 0.05);
  for (int threads : {2, 4}) {
    INFO(threads << " threads");
    const TileBuckets many = on_threads(threads);
    REQUIRE(many.tile_count() == one.tile_count());
    for (std::size_t t = 0; t < one.tile_count(); ++t)
      for (BucketKind kind : {BucketKind::Own, BucketKind::Halo})
        REQUIRE(io::test::read_bytes(bucket_path(many.directory(), t, kind)) ==
                io::test::read_bytes(bucket_path(one.directory(), t, kind)));
  }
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
    REQUIRE(std::filesystem::exists(bucket_path(directory, 0, BucketKind::Own)));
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
  const io::PointBlock cloud = test::make_cloud(3000, 1.0, 1.0, 2);
  test::write_ply(input, cloud);
  const BucketingOptions good = options_for(input, tmp, 500, 0.01);

  SECTION("truncated binary input") {
    std::vector<std::uint8_t> bytes = io::test::read_bytes(input);
    bytes.resize(bytes.size() - 100);
    const std::string cut = tmp.file("cut.ply");
    io::test::write_bytes(cut, bytes);
    BucketingOptions o = good;
    o.inputs = {cut};
    require_error([&] { bucket_points(o); }, ErrorCode::Truncated, "cut.ply");
  }
  SECTION("malformed line in the middle of an ascii input") {
    const std::string ascii = tmp.file("bad.ply");
    test::write_ply(ascii, cloud, io::PlyEncoding::Ascii);
    std::ifstream in(ascii);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t at = text.find('\n', text.size() / 2);
    text.insert(at + 1, "1.0 zebra 2.0\n");
    text.erase(text.rfind('\n', text.size() - 2) + 1);  // keep the declared count
    std::ofstream(ascii, std::ios::trunc) << text;
    BucketingOptions o = good;
    o.inputs = {ascii};
    require_error([&] { bucket_points(o); }, ErrorCode::Corrupted, "bad.ply");
  }
  SECTION("missing input") {
    BucketingOptions o = good;
    o.inputs = {tmp.file("absent.ply")};
    require_error([&] { bucket_points(o); }, ErrorCode::Io, "absent.ply");
  }
  SECTION("input changed after the first read") {
    // The halo function runs between the first and the second read.
    BucketingOptions o = good;
    io::PointBlock moved = cloud;
    moved.xyz[3 * 1500] += 5;  // leaves the first read's box
    o.halo_for = [&](const PointProbe&) {
      test::write_ply(input, moved);
      return 0.01;
    };
    require_error([&] { bucket_points(o); }, ErrorCode::Corrupted, "ok.ply: input changed between reads");
    test::write_ply(input, cloud);  // the first read sees the original again
    require_error([&] { bucket_points(o); }, ErrorCode::Corrupted, "point 1500 is new or outside");
    o.halo_for = [&](const PointProbe&) {
      test::write_ply(input, test::make_cloud(2999, 1.0, 1.0, 2));
      return 0.01;
    };
    require_error([&] { bucket_points(o); }, ErrorCode::Corrupted, "2999 finite points");
  }
  SECTION("bad options") {
    BucketingOptions o = good;
    o.target_points = 0;
    require_error([&] { bucket_points(o); }, ErrorCode::InvalidArgument, "ok.ply");
    o = good;
    o.halo_for = nullptr;
    require_error([&] { bucket_points(o); }, ErrorCode::InvalidArgument, "ok.ply");
    for (double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
      o.halo_for = [bad](const PointProbe&) { return bad; };
      require_error([&] { bucket_points(o); }, ErrorCode::InvalidArgument, "ok.ply: halo");
    }
  }
  SECTION("one point per tile is still a valid target") {
    BucketingOptions o = good;
    o.target_points = 1;
    const TileBuckets b = bucket_points(o);
    CHECK(b.tile_count() >= 2000);
    for (std::size_t t = 0; t < b.tile_count(); ++t) {
      REQUIRE((b.counts(t).own <= 1 || test::single_cell(b.layout().cell_rect(t))));
    }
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
  require_error([&] { buckets.load(buckets.tile_count(), block); }, ErrorCode::InvalidArgument,
                "out of range");
  const std::string path = bucket_path(buckets.directory(), 0, BucketKind::Halo);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 1);
  require_error([&] { buckets.load(0, block); }, ErrorCode::Corrupted, "tile-0-halo.bin");
}

TEST_CASE("bucketing: a cloud of only NaN points gives one empty tile", "[streaming][bucketer]") {
  TempDir tmp("bucketer-nan");
  const std::string input = tmp.file("nan.ply");
  test::write_ply(input, test::make_cloud(10, 1.0, 1.0, 3, 1));
  BucketingOptions o = options_for(input, tmp, 100, 0.1);
  bool asked = false;
  o.halo_for = [&](const PointProbe&) {
    asked = true;
    return 0.1;
  };
  const TileBuckets buckets = bucket_points(o);
  CHECK_FALSE(asked);  // one tile, so no halo to choose
  CHECK(buckets.halo() == 0);
  CHECK(buckets.dropped_non_finite() == 10);
  CHECK(buckets.point_count() == 0);
  REQUIRE(buckets.tile_count() == 1);
  io::PointBlock block;
  buckets.load(0, block);
  CHECK(block.size() == 0);
}

TEST_CASE("bucketing: a cloud that fits one tile stays in memory", "[streaming][bucketer]") {
  TempDir tmp("bucketer-resident");
  const std::string input = tmp.file("small.ply");
  const io::PointBlock cloud = test::make_cloud(500, 4.0, 3.0, 9, 50, true);
  test::write_ply(input, cloud);
  const TileBuckets buckets = bucket_points(options_for(input, tmp, 1000, 0.5));
  REQUIRE(buckets.tile_count() == 1);
  CHECK(std::filesystem::is_empty(buckets.directory()));  // no bucket files
  CHECK(buckets.counts(0).own == 490);
  io::PointBlock block;
  buckets.load(0, block);
  std::vector<double> finite;
  std::vector<float> normals;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (test::finite_point(&cloud.xyz[3 * i])) {
      finite.insert(finite.end(), &cloud.xyz[3 * i], &cloud.xyz[3 * i] + 3);
      normals.insert(normals.end(), &cloud.normals[3 * i], &cloud.normals[3 * i] + 3);
    }
  CHECK(block.xyz == finite);
  CHECK(block.normals == normals);
}

}  // namespace
}  // namespace sspc::streaming
