// Tiles of one cloud at two densities: each tile's patch radius follows its
// own density, the file still decodes tile by tile to exactly the full
// decode, and --max-error still binds every input point.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/tile_header.hpp"
#include "io/container_reader.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

constexpr double kSplit = 120;  // x: dense below, sparse above

// One relief, sampled at spacing 1 below x = kSplit and at spacing 2 above:
// four times fewer points per area, the same surface and scanner noise.
std::vector<double> two_densities() {
  sspc::test::CloudRng rng(733);
  std::vector<double> xyz;
  const auto add = [&](double x, double y) {
    xyz.insert(xyz.end(), {x, y, sspc::test::relief_height(x, y) + 0.05 * rng.normal()});
  };
  for (int j = 0; j < 120; ++j)
    for (int i = 0; i < 120; ++i) add(i + rng.uniform(-0.35, 0.35), j + rng.uniform(-0.35, 0.35));
  for (int j = 0; j < 60; ++j)
    for (int i = 0; i < 60; ++i) add(kSplit + 2 * i + rng.uniform(-0.7, 0.7), 2 * j + rng.uniform(-0.7, 0.7));
  return xyz;
}

// The radius scale in tile t's head.
int radius_scale(const sspc::io::ContainerReader& reader, std::size_t t) {
  return sspc::engine::read_tile_header(reader.read_tile_payload(t), sspc::engine::TileHeaderLayout::WithRadiusScale,
                                       "tile " + std::to_string(t))
      .radius_scale;
}

struct Fixture {
  sspc::test::ScratchDir dir{"adaptive-radius"};
  std::vector<double> input = two_densities();

  Fixture() { sspc::test::write_ply(dir.file("in.ply"), input); }

  sspc::streaming::CompressionReport compress(sspc::streaming::CompressOptions o,
                                              std::uint64_t tile_points = 3000) const {
    o.inputs = {dir.file("in.ply")};
    o.output = dir.file("out.sspc");
    o.tile_points = tile_points;
    std::filesystem::remove(o.output);
    return sspc::streaming::compress_file(o);
  }

  std::vector<double> decode(sspc::streaming::DecompressOptions d = {}) const {
    d.input = dir.file("out.sspc");
    d.output = dir.file("decoded.ply");
    std::filesystem::remove(d.output);
    sspc::streaming::decompress_file(d);
    return sspc::test::read_ply_points(d.output);
  }

  // Every tile decoded on its own, the parts joined in tile order.
  std::vector<double> decode_tile_by_tile(std::size_t tile_count) const {
    std::vector<double> joined;
    for (std::size_t t = 0; t < tile_count; ++t) {
      sspc::streaming::DecompressOptions d;
      d.tiles = std::vector<std::size_t>{t};
      const auto part = decode(d);
      joined.insert(joined.end(), part.begin(), part.end());
    }
    return joined;
  }
};

}  // namespace

TEST_CASE("sparse tiles get a larger radius, dense ones keep the container's", "[streaming][adaptive_radius]") {
  const Fixture f;
  const auto report = f.compress({});
  const auto reader = sspc::io::ContainerReader::open_file(f.dir.file("out.sspc"));
  REQUIRE(reader.tile_count() >= 6);
  std::size_t dense = 0, sparse = 0;
  for (std::size_t t = 0; t < reader.tile_count(); ++t) {
    const auto& e = reader.tile(t);
    INFO("tile " << t << " x " << e.bbox_min[0] << ".." << e.bbox_max[0] << ", R " << report.params.radius);
    if (e.bbox_max[0] <= kSplit) {
      CHECK(radius_scale(reader, t) == 0);
      ++dense;
    } else if (e.bbox_min[0] >= kSplit) {
      CHECK(radius_scale(reader, t) >= 1);
      ++sparse;
    }
  }
  CHECK(dense >= 2);
  CHECK(sparse >= 1);

  // Tiles of either radius decode alone to exactly their share.
  const std::vector<double> full = f.decode();
  CHECK(f.decode_tile_by_tile(reader.tile_count()) == full);
  // Each side decodes to about its own point count, whatever its radius.
  const auto count_sparse = [](const std::vector<double>& xyz) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < xyz.size(); i += 3) n += xyz[i] >= kSplit;
    return static_cast<double>(n);
  };
  const double in_sparse = count_sparse(f.input), out_sparse = count_sparse(full);
  const double in_dense = static_cast<double>(f.input.size() / 3) - in_sparse;
  const double out_dense = static_cast<double>(full.size() / 3) - out_sparse;
  INFO("sparse " << in_sparse << " -> " << out_sparse << ", dense " << in_dense << " -> " << out_dense);
  CHECK(std::abs(out_sparse - in_sparse) <= 0.1 * in_sparse);
  CHECK(std::abs(out_dense - in_dense) <= 0.1 * in_dense);
}

TEST_CASE("a given radius is kept in every tile", "[streaming][adaptive_radius]") {
  const Fixture f;
  sspc::streaming::CompressOptions o;
  o.codec.radius = 4.0;
  f.compress(o);
  const auto reader = sspc::io::ContainerReader::open_file(f.dir.file("out.sspc"));
  for (std::size_t t = 0; t < reader.tile_count(); ++t) CHECK(radius_scale(reader, t) == 0);
}

TEST_CASE("with --max-error tiles of every radius keep each input point within the bound",
          "[streaming][adaptive_radius]") {
  const Fixture f;
  sspc::streaming::CompressOptions o;
  o.codec.max_error = 0.12;
  f.compress(o);
  CHECK(sspc::test::farthest_from(f.input, f.decode()) <= 0.12);
}

namespace {

// A plane below x = kSplit, corrugations of about the patch radius above
// (the same density and noise): flat tiles and bent ones.
std::vector<double> flat_and_bent() {
  sspc::test::CloudRng rng(734);
  std::vector<double> xyz;
  for (int j = 0; j < 120; ++j)
    for (int i = 0; i < 240; ++i) {
      const double x = i + rng.uniform(-0.35, 0.35), y = j + rng.uniform(-0.35, 0.35);
      const double z = x < kSplit ? 0 : 3 * std::sin(x / 3) * std::sin(y / 3);
      xyz.insert(xyz.end(), {x, y, z + 0.05 * rng.normal()});
    }
  return xyz;
}

}  // namespace

TEST_CASE("with --flat-radius only flat tiles grow their radius", "[streaming][adaptive_radius]") {
  Fixture f;
  f.input = flat_and_bent();
  sspc::test::write_ply(f.dir.file("in.ply"), f.input);
  const auto scales = [&](bool flat_radius) {
    sspc::streaming::CompressOptions o;
    o.flat_radius = flat_radius;
    f.compress(o);
    const auto reader = sspc::io::ContainerReader::open_file(f.dir.file("out.sspc"));
    std::vector<std::pair<double, int>> out;  // (tile's x extent's middle, its scale)
    for (std::size_t t = 0; t < reader.tile_count(); ++t) {
      const auto& e = reader.tile(t);
      out.emplace_back((e.bbox_min[0] + e.bbox_max[0]) / 2, radius_scale(reader, t));
    }
    return out;
  };
  for (const auto& [x, s] : scales(false)) CHECK(s == 0);
  std::size_t flat = 0, bent = 0;
  for (const auto& [x, s] : scales(true)) {
    INFO("tile about x = " << x);
    if (x < kSplit - 20) {
      CHECK(s == 1);
      ++flat;
    } else if (x > kSplit + 20) {
      CHECK(s == 0);
      ++bent;
    }
  }
  CHECK(flat >= 2);
  CHECK(bent >= 2);
  // Tiles of either radius decode alone to exactly their share.
  const std::vector<double> full = f.decode();
  const auto reader = sspc::io::ContainerReader::open_file(f.dir.file("out.sspc"));
  CHECK(f.decode_tile_by_tile(reader.tile_count()) == full);
  // Grown patches still put out about the input's density.
  CHECK(std::abs(static_cast<double>(full.size()) - static_cast<double>(f.input.size())) <=
        0.1 * static_cast<double>(f.input.size()));
}

TEST_CASE("compress --surface-radius widens a one-tile file's R where the surface allows, and no tiled file's",
          "[streaming][adaptive_radius]") {
  const Fixture f;
  constexpr std::uint64_t kOneTile = 1u << 20;
  sspc::streaming::CompressOptions o;
  const double density_radius = f.compress(o, kOneTile).params.radius;
  o.surface_radius = true;
  const auto grown = f.compress(o, kOneTile);
  // Whole half octaves above the density's radius: a smooth relief allows some.
  const double steps = 2 * std::log2(grown.params.radius / density_radius);
  INFO("R " << density_radius << " -> " << grown.params.radius);
  CHECK(steps >= 1 - 1e-9);
  CHECK(std::abs(steps - std::round(steps)) < 1e-9);
  const std::vector<double> decoded = f.decode();
  const double in = static_cast<double>(f.input.size() / 3), out = static_cast<double>(decoded.size() / 3);
  CHECK(std::abs(out - in) <= 0.1 * in);

  // Tiled (3,000 points a tile): the option changes nothing.
  sspc::streaming::CompressOptions tiled;
  const double tiled_radius = f.compress(tiled).params.radius;
  tiled.surface_radius = true;
  CHECK(f.compress(tiled).params.radius == tiled_radius);
}
