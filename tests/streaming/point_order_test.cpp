// The compressed bytes follow from the point set, not from the order of the
// points: a tile codes its points in their canonical order, attributes
// with them; a shuffled file and a file cut in three compress as the file
// does (pass 1's probe, a hash sample, is tested in tile_bucketer_test).
// The one exception is a tile whose direct cells code smaller in the
// input's order (direct form 5), which a scanner's rows under a fine
// --max-error give (error_bound_test); these scenes have none.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/codec/analytic_atoms.hpp"
#include "engine/codec/codec_parameters.hpp"
#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/radial_grid.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "io/point_attributes.hpp"
#include "streaming/compressor.hpp"
#include "streaming/tile_attributes.hpp"
#include "streaming/tile_coding.hpp"
#include "tests/streaming/point_file_fixture.hpp"

namespace sspc::streaming {
namespace test = sspc::test;
namespace {

using io::ScalarType;

// The relief (spacing 1, noise 0.1) with an intensity and a class per
// point, and a few points written twice with other attributes.
io::PointBlock relief_with_attributes(int side, std::uint64_t seed) {
  io::PointBlock b;
  b.xyz = test::make_relief(side, 0.1, seed).noisy;
  b.set_attribute_fields({io::make_attribute_field("intensity", ScalarType::U16),
                          io::make_attribute_field("classification", ScalarType::U8)});
  b.attributes.resize(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    b.attributes.set(0, i, std::round(500 + 40 * b.xyz[3 * i + 2]));
    b.attributes.set(1, i, b.xyz[3 * i] < 0.5 * side ? 2 : 6);
  }
  const io::PointBlock first = b;
  for (std::size_t i = 0; i < first.size(); i += 97) {
    b.append(first, i);
    b.attributes.set(0, b.size() - 1, 7);
  }
  return b;
}

}  // namespace

TEST_CASE("a tile codes to the same bytes, attributes too, whatever the order of its points", "[streaming][order]") {
  const io::PointBlock cloud = relief_with_attributes(70, 23);
  // Own points: x below 45; the rest is the halo, as a bucket gives them.
  TilePoints tile;
  tile.points.set_attribute_fields(cloud.attributes.fields());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.xyz[3 * i] < 45) tile.points.append(cloud, i);
  tile.own = tile.points.size();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.xyz[3 * i] >= 45) tile.points.append(cloud, i);
  tile.box.min = {0, 0, -10};
  tile.box.max = {45, 70, 10};

  TileCodingContext context;
  const engine::PointKdTree tree(cloud.xyz);
  context.params = engine::derive_parameters(engine::estimate_spacing(tree), {});
  const engine::RadialGrid grid(context.params.bins, context.params.radius);
  // The analytic atoms are six: the dictionary is all of them.
  context.atoms = engine::analytic_atoms(grid);
  context.params.atoms = static_cast<int>(context.atoms.cols());
  context.params.sparsity = std::min(context.params.sparsity, context.params.atoms);
  context.frame.bbox_min = {-1, -1, -10};
  context.frame.bbox_max = {71, 71, 10};
  context.frame.halo = 1.5 * context.params.radius;
  for (int a = 0; a < 3; ++a) context.frame.origin[a] = context.frame.bbox_min[a] - context.frame.halo;
  context.attributes = plan_attributes(cloud.attributes.fields(), {2000, 6}, {});

  const auto code = [&](const TilePoints& given) {
    TileCoder coder(context, [&](std::size_t) { return given; }, nullptr, "tile", std::size_t{64} << 20);
    return coder.code(*coder.open(0));
  };
  const FinishedTile first = code(tile);
  REQUIRE(first.payload.size() > 100);
  REQUIRE(first.attribute_section.size() > 10);
  REQUIRE(first.seeds > 10);
  for (std::uint32_t seed : {1u, 2u}) {
    TilePoints other = tile;
    other.points = test::shuffled(test::shuffled(tile.points, 0, tile.own, seed), tile.own, tile.points.size(), seed);
    REQUIRE(other.points.xyz != tile.points.xyz);
    const FinishedTile again = code(other);
    CHECK(again.payload == first.payload);
    CHECK(again.attribute_section == first.attribute_section);
    CHECK(again == first);
  }
}

TEST_CASE("compress: a shuffled file and the file cut in three give the file's coding", "[streaming][order]") {
  const io::PointBlock cloud = relief_with_attributes(200, 61);
  const test::PointFileFixture whole("order-whole", cloud);
  const test::PointFileFixture mixed("order-mixed", test::shuffled(cloud, 0, cloud.size(), 9));
  const auto compress = [](const std::vector<std::string>& inputs, const std::string& out) {
    CompressOptions o;
    o.inputs = inputs;
    o.output = out;
    o.tile_points = 12000;
    o.threads = 2;
    return compress_file(o);
  };
  const CompressionReport one = compress({whole.input}, whole.dir.file("one.sspc"));
  REQUIRE(one.tiles > 1);
  // The same file name in another directory: the same bytes, whole.
  compress({mixed.input}, mixed.dir.file("mixed.sspc"));
  CHECK(test::same_file_bytes(whole.dir.file("one.sspc"), mixed.dir.file("mixed.sspc")));
  // Three files of the shuffled points: the same coding, other sources.
  std::vector<std::string> thirds;
  const std::size_t n = mixed.points.size();
  for (int k = 0; k < 3; ++k) {
    io::PointBlock part;
    part.set_attribute_fields(cloud.attributes.fields());
    for (std::size_t i = k * n / 3; i < (k + 1) * n / 3; ++i) part.append(mixed.points, i);
    thirds.push_back(mixed.dir.file("part" + std::to_string(k) + ".ply"));
    io::PointWriterOptions w;
    w.attributes = part.attributes.fields();
    w.double_precision = true;
    auto writer = io::open_point_writer(thirds.back(), w);
    writer->write(part);
    writer->commit();
  }
  compress(thirds, mixed.dir.file("thirds.sspc"));
  CHECK(test::same_coding(whole.dir.file("one.sspc"), mixed.dir.file("thirds.sspc")));
  CHECK_FALSE(test::same_file_bytes(whole.dir.file("one.sspc"), mixed.dir.file("thirds.sspc")));
}

}  // namespace sspc::streaming
