// Filled direct points: how many come back, where they go, and the direct
// head and tile streams that carry their count.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

#include "engine/codec/direct_fill.hpp"
#include "engine/codec/direct_stream.hpp"
#include "engine/codec/tile_streams.hpp"
#include "engine/coding/byte_stream.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::engine::CodecParameters;
using sspc::engine::DirectCell;
using sspc::engine::DirectForm;
using sspc::engine::DirectHead;
using sspc::engine::TileContent;

double nearest_distance(const std::vector<double>& points, const double* p) {
  double best = 1e300;
  for (std::size_t i = 0; i < points.size(); i += 3)
    best = std::min(best, std::hypot(points[i] - p[0], points[i + 1] - p[1], points[i + 2] - p[2]));
  return best;
}

CodecParameters filled_parameters() {
  CodecParameters p = sspc::test::test_parameters();
  p.tile_radius_scales = p.direct_sweeps = p.direct_point_fill = true;
  return p;
}

}  // namespace

TEST_CASE("filled points follow the coded ones, as many as stated, inside the region", "[codec][direct_fill]") {
  const double step = 0.1;
  const sspc::engine::TileHeader header = sspc::test::boundless_tile({0, 0, 0});
  // A line of cell centres, one isolated point far from it, and a copy.
  std::vector<double> coded;
  for (int k = 0; k < 20; ++k) coded.insert(coded.end(), {0.05 + step * k, 0.05, 0.05});
  coded.insert(coded.end(), {5, 5, 5});
  coded.insert(coded.end(), {0.05, 0.05, 0.05});
  for (const std::size_t filled : {std::size_t{1}, std::size_t{13}, std::size_t{22}, std::size_t{150}}) {
    INFO(filled << " filled");
    std::vector<double> out;
    sspc::engine::fill_direct_points(coded, filled, step, header, out);
    REQUIRE(out.size() == 3 * filled);
    for (std::size_t i = 0; i < out.size(); i += 3) {
      // Along the line, within a quarter of the way to a neighbour's centre.
      CHECK(out[i + 1] == Approx(0.05));
      CHECK(out[i + 2] == Approx(0.05));
      CHECK(nearest_distance(coded, &out[i]) <= 0.5 * step + 1e-12);
    }
    std::vector<double> again;
    sspc::engine::fill_direct_points(coded, filled, step, header, again);
    CHECK(again == out);
  }
  // A point with no coded neighbour takes a share only when none has one.
  const std::vector<double> alone{1, 1, 1, 3, 3, 3};
  std::vector<double> out;
  sspc::engine::fill_direct_points(alone, 12, step, header, out);
  REQUIRE(out.size() == 36);
  for (std::size_t i = 0; i < out.size(); i += 3) CHECK(nearest_distance(alone, &out[i]) <= 0.25 * step + 1e-12);
  // A region clamps them as it clamps the cells.
  sspc::engine::TileHeader narrow = header;
  narrow.region_max = {1.0, 1.0, 1.02};
  out.clear();
  sspc::engine::fill_direct_points(alone, 12, step, narrow, out);
  for (std::size_t i = 0; i < out.size(); i += 3) CHECK(out[i + 2] < 1.02);
}

TEST_CASE("the direct head carries the filled count only where the parameters say so", "[codec][direct_fill]") {
  const CodecParameters p = filled_parameters();
  for (const DirectHead& h : {DirectHead{9, DirectForm::Cells, 9, {{100, 200, 300}, 5}, 31},
                              DirectHead{70, DirectForm::Sweeps, 0, {}, 4}, DirectHead{70, DirectForm::Split, 20, {{1, 2, 3}, 7}, 0}}) {
    sspc::engine::ByteWriter w;
    sspc::engine::write_direct_head(w, h, p);
    const std::vector<std::uint8_t> bytes = w.take();
    sspc::engine::ByteReader r(bytes, "test head");
    const DirectHead back = sspc::engine::read_direct_head(r, p);
    r.expect_end();
    CHECK(back.filled == h.filled);
    CHECK(back.count == h.count);
    CHECK(back.cells == h.cells);
  }
  // Parameters without the fill refuse to write a count.
  CodecParameters plain = p;
  plain.direct_point_fill = false;
  sspc::engine::ByteWriter w;
  CHECK(sspc::test::code_of([&] {
          sspc::engine::write_direct_head(w, DirectHead{9, DirectForm::Cells, 9, {{1, 1, 1}, 5}, 3}, plain);
        }) == sspc::ErrorCode::Internal);
}

TEST_CASE("tile streams state the input points their cells stand for", "[codec][direct_fill]") {
  sspc::test::CloudRng rng(71);
  std::vector<DirectCell> cells = sspc::test::random_direct_cells(300, 1000, 64, rng);
  TileContent content = TileContent::of({}, cells);
  content.direct_input_points = 1000;  // several input points in most cells
  for (const bool fill : {true, false}) {
    CodecParameters p = filled_parameters();
    p.direct_point_fill = fill;
    const sspc::engine::EncodedTile tile = sspc::engine::encode_tile_streams(content, p);
    const TileContent back = sspc::engine::decode_tile_streams(tile.payload, p, "test tile");
    CHECK(back.direct == cells);
    CHECK(back.direct_filled == (fill ? 1000 - cells.size() : 0));
  }
}

TEST_CASE("filled points are the same however the neighbour visits run", "[codec][direct_fill]") {
  const double step = 0.1;
  const sspc::engine::TileHeader header = sspc::test::boundless_tile({0, 0, 0});
  // A patchy sheet of cell centres, several pieces of visits long.
  std::vector<double> coded;
  sspc::test::CloudRng rng(31);
  for (int j = 0; j < 160; ++j)
    for (int i = 0; i < 160; ++i)
      if (rng.below(3) != 0) coded.insert(coded.end(), {0.05 + step * i, 0.05 + step * j, 0.05 + step * (i % 7 == 0)});
  REQUIRE(coded.size() / 3 > 3 * 4096);
  std::vector<double> in_turn;
  sspc::engine::fill_direct_points(coded, 5000, step, header, in_turn);
  REQUIRE(in_turn.size() == 3 * 5000);
  // Pieces backwards, then each on a thread of its own.
  const sspc::engine::PieceRunner backwards = [](std::size_t n, const std::function<void(std::size_t)>& body) {
    for (std::size_t p = n; p-- > 0;) body(p);
  };
  const sspc::engine::PieceRunner threads = [](std::size_t n, const std::function<void(std::size_t)>& body) {
    std::vector<std::thread> pool;
    for (std::size_t p = 0; p < n; ++p) pool.emplace_back(body, p);
    for (std::thread& t : pool) t.join();
  };
  for (const sspc::engine::PieceRunner& run : {backwards, threads}) {
    std::vector<double> out;
    sspc::engine::fill_direct_points(coded, 5000, step, header, out, run);
    CHECK(out == in_turn);
  }
}
