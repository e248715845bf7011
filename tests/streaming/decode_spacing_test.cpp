// Decoding at a requested spacing (`decompress --spacing`, in the input's
// own measure) or density (`--points-per-unit-area`): the count follows
// the request on a synthetic surface, patches and direct points alike, a tile decoded alone gives exactly its share of a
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

#include "engine/codec/codec_parameters.hpp"
#include "engine/geometry/kd_tree.hpp"
#include "engine/metrics/normal_estimator.hpp"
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
    o.density.spacing = spacing;
    return decode(in, o);
  }

  PointBlock decode_at_density(const std::string& in, double points_per_unit_area) const {
    DecompressOptions o;
    o.density.points_per_unit_area = points_per_unit_area;
    return decode(in, o);
  }

  double stored_input_spacing(const std::string& in) const {
    const auto reader = sspc::io::ContainerReader::open_file(dir.file(in));
    const std::vector<std::uint8_t> bytes(reader.parameters().begin(), reader.parameters().end());
    return sspc::engine::parse_parameters(bytes).input_spacing;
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

TEST_CASE("spacing: four times the input's median spacing gives a sixteenth of the points",
          "[streaming][spacing]") {
  const SpacingFixture f(relief_block(200, 301));
  f.compress("s.sspc", 12000);
  // The unit is the input's own median nearest-neighbour distance, as a
  // user measures it (a jittered grid's is well under its step), and the
  // file stores the encoder's measure of it.
  const double m = sspc::engine::median_nn_spacing(f.points.xyz);
  const double stored = f.stored_input_spacing("s.sspc");
  INFO("input median spacing " << m << ", stored " << stored);
  REQUIRE(m > 0);
  REQUIRE(m < 0.9 * kInputSpacing);
  CHECK(stored == Approx(m).epsilon(0.05));
  const double full = static_cast<double>(f.decode_at("s.sspc", std::nullopt).size());
  REQUIRE(full > 0.9 * static_cast<double>(f.points.size()));
  const double coarse = static_cast<double>(f.decode_at("s.sspc", 4 * m).size());
  INFO("full " << full << ", at 4x the spacing " << coarse);
  CHECK(coarse >= 0.75 * full / 16);
  CHECK(coarse <= 1.25 * full / 16);
  // Finer than the input works too: the surface is continuous.
  const double fine = static_cast<double>(f.decode_at("s.sspc", 0.5 * m).size());
  INFO("at half the spacing " << fine);
  CHECK(fine >= 0.75 * 4 * full);
  CHECK(fine <= 1.25 * 4 * full);
  // A density is one lattice everywhere: a square of side 4 per point over
  // the relief's 200 x 200 (a little more surface than that, for its slopes).
  const double lattice = static_cast<double>(f.decode_at_density("s.sspc", 1 / 16.0).size());
  INFO("at 1/16 point per unit area " << lattice);
  CHECK(lattice >= 0.9 * 200 * 200 / 16.0);
  CHECK(lattice <= 1.3 * 200 * 200 / 16.0);
}

TEST_CASE("spacing: a scaled density thins the direct points by the same share", "[streaming][spacing]") {
  const SpacingFixture f(relief_block(200, 303));
  // A tight bound sends many points to the direct layer.
  const CompressionReport r = f.compress("d.sspc", 100000, 0.15);
  REQUIRE(r.direct_points > 2000);
  const double m = f.stored_input_spacing("d.sspc");
  REQUIRE(m > 0);
  const double full = static_cast<double>(f.decode_at("d.sspc", std::nullopt).size());
  const double coarse = static_cast<double>(f.decode_at("d.sspc", 3 * m).size());
  INFO("direct " << r.direct_points << ", full " << full << ", at 3x " << coarse);
  CHECK(coarse >= 0.8 * full / 9);
  CHECK(coarse <= 1.2 * full / 9);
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
  using sspc::streaming::checked_density;
  CHECK_THROWS_AS(checked_density(1.0, 1.0), sspc::Error);
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    INFO(bad);
    CHECK_THROWS_AS(checked_density(bad, std::nullopt), sspc::Error);
    CHECK_THROWS_AS(checked_density(std::nullopt, bad), sspc::Error);
  }
  CHECK_FALSE(checked_density(std::nullopt, std::nullopt).given());
  CHECK(checked_density(0.25, std::nullopt).spacing == 0.25);
  CHECK(checked_density(std::nullopt, 4.0).points_per_unit_area == 4.0);
  try {
    checked_density(1.0, 2.0);
  } catch (const sspc::Error& e) {
    CHECK(e.code() == sspc::ErrorCode::InvalidArgument);
  }

  const SpacingFixture f(relief_block(60, 304));
  f.compress("e.sspc", 100000);
  DecompressOptions o;
  o.input = f.dir.file("e.sspc");
  o.output = f.dir.file("e.ply");
  o.density.spacing = -2;
  try {
    sspc::streaming::decompress_file(o);
    FAIL("a negative spacing was decoded");
  } catch (const sspc::Error& e) {
    CHECK(e.code() == sspc::ErrorCode::InvalidArgument);
    CHECK(std::string(e.what()).find("e.sspc") != std::string::npos);
  }
  CHECK_FALSE(std::filesystem::exists(o.output));
}
