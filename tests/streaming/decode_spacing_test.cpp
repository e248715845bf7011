// Decoding at a requested spacing (`decompress --spacing`): the count
// follows the spacing asked for on a synthetic surface whose stored
// spacing is known, a tile decoded alone gives exactly its share of a
// full decode at a coarse and at a fine spacing (patches and direct points
// both), a box query gives the crop (engine thinning:
// tests/codec/lattice_thinning_test.cpp), attributes come from the nearest
// stored-density point, and bad requests are refused before any output.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "engine/geometry/kd_tree.hpp"
#include "error/error.hpp"
#include "io/container_reader.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"
#include "tests/streaming/point_file_fixture.hpp"

namespace {

using sspc::io::PointBlock;
using sspc::streaming::CompressionReport;
using sspc::streaming::CompressOptions;
using sspc::streaming::DecompressOptions;
using sspc::streaming::QueryBox;

constexpr double kSigma = 0.1;
constexpr double kInputSpacing = 1;  // make_relief's grid, jittered

PointBlock relief_block(int side, std::uint64_t seed) {
  PointBlock b;
  b.xyz = sspc::test::make_relief(side, kSigma, seed).noisy;
  return b;
}

// A relief with an intensity that follows the height.
PointBlock attributed_relief() {
  PointBlock b = relief_block(120, 88);
  b.set_attribute_fields({sspc::io::make_attribute_field("intensity", sspc::io::ScalarType::U16)});
  b.attributes.resize(b.size());
  for (std::size_t i = 0; i < b.size(); ++i)
    b.attributes.set(0, i, std::clamp(1000 + 40 * b.xyz[3 * i + 2] + 5 * std::sin(0.3 * b.xyz[3 * i]), 0.0, 65535.0));
  return b;
}

struct SpacingFixture : sspc::test::PointFileFixture {
  std::string temp = dir.file("tmp");

  explicit SpacingFixture(PointBlock cloud) : PointFileFixture("decode-spacing", std::move(cloud)) {
    std::filesystem::create_directory(temp);
  }

  // max_error: a bound that sends the points the patches miss to the
  // direct layer, which is thinned rather than resampled.
  CompressionReport compress(const std::string& out, std::uint64_t tile_points, double max_error = 0) const {
    CompressOptions o;
    o.inputs = {input};
    o.output = dir.file(out);
    o.temp_dir = temp;
    o.threads = 2;
    o.tile_points = tile_points;
    o.codec.error = kSigma;
    if (max_error > 0) o.codec.max_error = max_error;
    return sspc::streaming::compress_file(o);
  }

  PointBlock decode_at(const std::string& in, std::optional<double> spacing, DecompressOptions o = {}) const {
    o.spacing = spacing;
    return decode(in, o);
  }

  PointBlock decode_tile_by_tile(const std::string& in, double spacing) const {
    PointBlock joined;
    const auto reader = sspc::io::ContainerReader::open_file(dir.file(in));
    for (std::size_t t = 0; t < reader.tile_count(); ++t) {
      DecompressOptions o;
      o.tiles = std::vector<std::size_t>{t};
      PointBlock tile = decode_at(in, spacing, o);
      if (t == 0) joined.set_attribute_fields(tile.attributes.fields());
      joined.append_all(tile);
    }
    return joined;
  }
};

}  // namespace

TEST_CASE("spacing: four times the stored spacing gives a sixteenth of the points", "[streaming][spacing]") {
  const SpacingFixture f(relief_block(200, 301));
  f.compress("s.sspc", 12000);
  const double full = static_cast<double>(f.decode_at("s.sspc", std::nullopt).size());
  REQUIRE(full > 0.9 * static_cast<double>(f.points.size()));
  const double coarse = static_cast<double>(f.decode_at("s.sspc", 4 * kInputSpacing).size());
  INFO("full " << full << ", at 4x the spacing " << coarse);
  CHECK(coarse >= 0.75 * full / 16);
  CHECK(coarse <= 1.25 * full / 16);
  // Finer than stored works too: the surface is continuous.
  const double fine = static_cast<double>(f.decode_at("s.sspc", 0.5 * kInputSpacing).size());
  INFO("at half the spacing " << fine);
  CHECK(fine >= 0.75 * 4 * full);
  CHECK(fine <= 1.25 * 4 * full);
  // The same request as a density.
  CHECK(sspc::streaming::requested_spacing(std::nullopt, 1 / 16.0) == 4.0);
}

TEST_CASE("spacing: every tile decodes alone to its share of the full decode, coarse and fine",
          "[streaming][spacing]") {
  const SpacingFixture f(relief_block(200, 302));
  const CompressionReport r = f.compress("t.sspc", 6000, 0.2);
  REQUIRE(r.tiles >= 6);
  REQUIRE(r.direct_points > 50);
  for (const double spacing : {3.0, 0.7}) {
    INFO("spacing " << spacing);
    const PointBlock full = f.decode_at("t.sspc", spacing);
    REQUIRE(full.size() > 100);
    const PointBlock joined = f.decode_tile_by_tile("t.sspc", spacing);
    CHECK(joined.xyz == full.xyz);

    // A box across a tile corner gives exactly the crop of the full decode.
    const auto reader = sspc::io::ContainerReader::open_file(f.dir.file("t.sspc"));
    const auto& e = reader.tile(0);
    QueryBox q;
    for (int a = 0; a < 2; ++a) {
      q.min[a] = e.bbox_max[a] - 25;
      q.max[a] = e.bbox_max[a] + 20;
    }
    q.min[2] = -1e9;
    q.max[2] = 1e9;
    DecompressOptions o;
    o.box = q;
    const PointBlock got = f.decode_at("t.sspc", spacing, o);
    std::vector<double> crop;
    for (std::size_t p = 0; p < full.xyz.size(); p += 3)
      if (sspc::io::region_contains(q.region(), &full.xyz[p])) crop.insert(crop.end(), &full.xyz[p], &full.xyz[p] + 3);
    REQUIRE(crop.size() > 30);
    CHECK(got.xyz == crop);
  }
}

TEST_CASE("spacing: attributes are those of the nearest stored-density point of the tile",
          "[streaming][spacing]") {
  const SpacingFixture f(attributed_relief());
  f.compress("a.sspc", 5000);
  const PointBlock coarse = f.decode_at("a.sspc", 2.5);
  const PointBlock full = f.decode_at("a.sspc", std::nullopt);
  REQUIRE(coarse.attributes.fields() == full.attributes.fields());
  REQUIRE(coarse.size() > 500);
  REQUIRE(coarse.size() < full.size() / 3);
  // The points themselves do not depend on the attributes.
  DecompressOptions none;
  none.attributes = std::vector<std::string>{};
  CHECK(f.decode_at("a.sspc", 2.5, none).xyz == coarse.xyz);
  // Tile by tile (a tile decodes alone, so its points take values from its
  // own points), the nearest full point carries the same value, within a
  // hair of rounding: the file holds floats.
  const auto reader = sspc::io::ContainerReader::open_file(f.dir.file("a.sspc"));
  REQUIRE(reader.tile_count() >= 3);
  std::size_t checked = 0, unmatched = 0;
  for (std::size_t t = 0; t < reader.tile_count(); ++t) {
    DecompressOptions one;
    one.tiles = std::vector<std::size_t>{t};
    const PointBlock tile_full = f.decode_at("a.sspc", std::nullopt, one);
    const PointBlock tile_coarse = f.decode_at("a.sspc", 2.5, one);
    const sspc::engine::PointKdTree tree(tile_full.xyz);
    for (std::size_t i = 0; i < tile_coarse.size(); ++i) {
      std::uint32_t near[4];
      double d_sq[4];
      const std::size_t k = tree.knn_search(&tile_coarse.xyz[3 * i], 4, near, d_sq);
      bool found = false;
      for (std::size_t j = 0; j < k && !found; ++j)
        found = std::sqrt(d_sq[j]) <= std::sqrt(d_sq[0]) + 1e-4 &&
                tile_full.attributes.get(0, near[j]) == tile_coarse.attributes.get(0, i);
      unmatched += !found;
      ++checked;
    }
  }
  CHECK(checked == coarse.size());
  CHECK(unmatched == 0);
}

TEST_CASE("spacing: bad requests are refused before any output", "[streaming][spacing]") {
  using sspc::streaming::requested_spacing;
  CHECK_THROWS_AS(requested_spacing(1.0, 1.0), sspc::Error);
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    INFO(bad);
    CHECK_THROWS_AS(requested_spacing(bad, std::nullopt), sspc::Error);
    CHECK_THROWS_AS(requested_spacing(std::nullopt, bad), sspc::Error);
  }
  CHECK(requested_spacing(std::nullopt, std::nullopt) == std::nullopt);
  CHECK(requested_spacing(0.25, std::nullopt) == 0.25);
  try {
    requested_spacing(1.0, 2.0);
  } catch (const sspc::Error& e) {
    CHECK(e.code() == sspc::ErrorCode::InvalidArgument);
  }

  const SpacingFixture f(relief_block(60, 304));
  f.compress("e.sspc", 100000);
  DecompressOptions o;
  o.input = f.dir.file("e.sspc");
  o.output = f.dir.file("e.ply");
  o.spacing = -2;
  try {
    sspc::streaming::decompress_file(o);
    FAIL("a negative spacing was decoded");
  } catch (const sspc::Error& e) {
    CHECK(e.code() == sspc::ErrorCode::InvalidArgument);
    CHECK(std::string(e.what()).find("e.sspc") != std::string::npos);
  }
  CHECK_FALSE(std::filesystem::exists(o.output));
}
