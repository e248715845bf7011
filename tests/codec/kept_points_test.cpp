// Kept points (engine/codec/kept_points.hpp): every point of a tile once,
// in lattice order or in sequence, through the tile decoder's one path; the
// parameters blob that announces them; and payloads cut or damaged anywhere
// refused with sspc::Error, never more points than declared.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "engine/codec/cell_sequence.hpp"
#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/kept_points.hpp"
#include "engine/codec/tile_streams.hpp"
#include "engine/coding/byte_stream.hpp"
#include "engine/coding/range_coder.hpp"
#include "error/error.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::CodecParameters;
using sspc::engine::DirectCell;
using sspc::engine::KeptOrder;
using sspc::engine::TileHeader;

CodecParameters kept_parameters(double step) {
  CodecParameters p;
  p.radius = p.seed_step = p.coefficient_step = p.direct_step = step;
  p.target_error = p.direct_error = step;  // direct_step_for(step) > step
  p.atoms = p.sparsity = 1;
  p.error_bound = p.tile_radius_scales = p.direct_sweeps = p.kept_points = true;
  sspc::engine::validate_parameters(p);
  return p;
}

TileHeader region(double side) {
  TileHeader h;
  h.region_max = {side, side, side};
  h.origin = {-0.5, -0.5, -0.5};
  return h;
}

// A scan-like walk with duplicates and points of one cell: what kept tiles see.
std::vector<double> walk(std::size_t n, double side, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> step(-0.8, 1.2), jump(0, side);
  std::vector<double> xyz;
  double p[3] = {side / 2, side / 2, side / 2};
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 97 == 0)
      for (double& c : p) c = jump(rng);
    if (i % 5 != 0)
      for (double& c : p) c = std::clamp(c + step(rng), 0.0, side * (1 - 1e-9));
    xyz.insert(xyz.end(), {p[0], p[1], p[2]});
  }
  return xyz;
}

std::vector<DirectCell> cells_of(const CodecParameters& p, const TileHeader& h, const std::vector<double>& xyz,
                                 const std::vector<std::uint32_t>& order) {
  const sspc::engine::DirectLattice lattice(h, p.direct_step);
  std::vector<DirectCell> out;
  for (std::uint32_t i : order) out.push_back(lattice.cell_of(&xyz[3 * i]));
  return out;
}

}  // namespace

TEST_CASE("kept points decode to every input point's cell once, in either order", "[codec][kept]") {
  const CodecParameters p = kept_parameters(1.0);
  const TileHeader h = region(400);
  const std::vector<double> xyz = walk(5000, 400, 7);
  for (const KeptOrder order : {KeptOrder::Lattice, KeptOrder::Sequence}) {
    INFO("order " << static_cast<int>(order));
    const auto kept = sspc::engine::encode_kept_points(p, h, xyz, order);
    REQUIRE(kept.order.size() == 5000);
    std::vector<std::uint32_t> sorted = kept.order;
    std::sort(sorted.begin(), sorted.end());
    for (std::uint32_t i = 0; i < sorted.size(); ++i) REQUIRE(sorted[i] == i);
    const auto decoded = sspc::engine::decode_kept_points(kept.streams, "test tile");
    CHECK(decoded.order == order);
    CHECK(decoded.cells == cells_of(p, h, xyz, kept.order));
    if (order == KeptOrder::Sequence)
      for (std::uint32_t i = 0; i < kept.order.size(); ++i) REQUIRE(kept.order[i] == i);
    const auto head = sspc::engine::kept_points_head(kept.streams, "test tile");
    CHECK(head.points == 5000);
    CHECK(head.cells == kept.cells);
    CHECK(head.cell_bytes + head.repeat_bytes == kept.cell_bytes + kept.repeat_bytes);
    CHECK(head.head_bytes + head.cell_bytes + head.repeat_bytes == kept.streams.size());
  }
}

TEST_CASE("kept points wider than 2^21 cells go as several windows", "[codec][kept]") {
  const CodecParameters p = kept_parameters(1e-3);
  const TileHeader h = region(9000);  // 9e6 cells a side: blocks of 2^21 along every axis
  std::vector<double> xyz;
  for (int i = 0; i < 300; ++i) xyz.insert(xyz.end(), {i * 29.9, std::fmod(i * 7919.0, 8999.0), i % 3 * 4000.0});
  const auto kept = sspc::engine::encode_kept_points(p, h, xyz, KeptOrder::Lattice);
  const auto decoded = sspc::engine::decode_kept_points(kept.streams, "wide tile");
  CHECK(decoded.cells == cells_of(p, h, xyz, kept.order));
}

TEST_CASE("a tile of no kept points is one varint", "[codec][kept]") {
  const auto kept = sspc::engine::encode_kept_points(kept_parameters(1), region(10), {});
  CHECK(kept.streams == std::vector<std::uint8_t>{0});
  CHECK(sspc::engine::decode_kept_points(kept.streams, "empty").cells.empty());
}

TEST_CASE("the tile streams decoder reads kept payloads when the parameters say so", "[codec][kept]") {
  const CodecParameters p = kept_parameters(0.5);
  const TileHeader h = region(100);
  const std::vector<double> xyz = walk(800, 100, 3);
  const auto kept = sspc::engine::encode_kept_points(p, h, xyz, KeptOrder::Sequence);
  const auto content = sspc::engine::decode_tile_streams(kept.streams, p, "tile 0");
  CHECK(content.records.empty());
  CHECK(content.in_input_order);
  CHECK(content.direct == cells_of(p, h, xyz, kept.order));
  CHECK(sspc::engine::tile_stream_head(kept.streams, p, "tile 0").direct.count == 800);
}

TEST_CASE("cut or damaged kept payloads are refused, never decoded past their count", "[codec][kept]") {
  const CodecParameters p = kept_parameters(1.0);
  const TileHeader h = region(200);
  const std::vector<double> xyz = walk(600, 200, 11);
  for (const KeptOrder order : {KeptOrder::Lattice, KeptOrder::Sequence}) {
    const auto bytes = sspc::engine::encode_kept_points(p, h, xyz, order).streams;
    for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
      const std::vector<std::uint8_t> part(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut));
      const ErrorCode e = sspc::test::code_of([&] { sspc::engine::decode_kept_points(part, "cut"); });
      INFO("cut at " << cut);
      // A size past what is left is LimitExceeded, as in every payload head.
      CHECK((e == ErrorCode::Truncated || e == ErrorCode::Corrupted || e == ErrorCode::LimitExceeded));
    }
    std::mt19937 rng(5);
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<std::uint8_t> damaged = bytes;
      damaged[rng() % damaged.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      std::size_t decoded = 0;
      try {
        decoded = sspc::engine::decode_kept_points(damaged, "damaged").cells.size();
      } catch (const sspc::Error&) {
        continue;
      }
      // What decodes holds exactly the points its head declares.
      CHECK(decoded == sspc::engine::kept_points_head(damaged, "damaged").points);
    }
  }
}

TEST_CASE("an unknown point order is refused", "[codec][kept]") {
  const std::vector<std::uint8_t> bytes{3, 3, 0, 0, 0, 0};
  CHECK(sspc::test::code_of([&] { sspc::engine::decode_kept_points(bytes, "t"); }) == ErrorCode::Corrupted);
}

TEST_CASE("kept-point parameters round-trip as SPP5; an unknown point mode is refused", "[codec][kept]") {
  const CodecParameters p = kept_parameters(0.01);
  std::vector<std::uint8_t> bytes = sspc::engine::serialize_parameters(p);
  CHECK(bytes[0] == 0x53);
  CHECK(bytes[3] == 0x35);  // "SPP5"
  const CodecParameters back = sspc::engine::parse_parameters(bytes);
  CHECK(back.kept_points);
  CHECK(back.direct_step == p.direct_step);
  bytes.back() = 3;  // mode 2 is resampled points with filled direct points
  CHECK(sspc::test::code_of([&] { sspc::engine::parse_parameters(bytes); }) == ErrorCode::VersionUnsupported);
  CodecParameters unbound = p;
  unbound.error_bound = false;
  CHECK_THROWS_AS(sspc::engine::validate_parameters(unbound), sspc::Error);
  // Resampling parameters keep their SPP4 tag.
  CodecParameters resampled = p;
  resampled.kept_points = false;
  CHECK(sspc::engine::serialize_parameters(resampled)[3] == 0x34);
}

// A sequence of order 1, written before the z prediction adapted: its
// stream predicts z by the nearest recent cell alone, and reads so still.
TEST_CASE("a kept sequence of order 1 decodes with the nearest cell's z", "[codec][kept]") {
  const CodecParameters p = kept_parameters(0.5);
  const TileHeader h = region(100);
  const std::vector<double> xyz = walk(600, 100, 9);
  std::vector<std::uint32_t> input_order(600);
  for (std::uint32_t i = 0; i < input_order.size(); ++i) input_order[i] = i;
  const std::vector<DirectCell> cells = cells_of(p, h, xyz, input_order);
  sspc::engine::RangeEncoder coder;
  sspc::engine::encode_cell_steps(coder, cells, sspc::engine::ZPrediction::Nearest);
  const std::vector<std::uint8_t> stream = coder.finish();
  sspc::engine::ByteWriter w;
  w.write_varint(cells.size());
  w.write_varint(1);
  for (int a = 0; a < 3; ++a) w.write_varint(cells[0][a]);
  w.write_varint(stream.size());
  w.write_bytes(stream);
  const std::vector<std::uint8_t> old_payload = w.take();
  const sspc::engine::DecodedKeptPoints decoded = sspc::engine::decode_kept_points(old_payload, "order 1");
  CHECK(decoded.order == KeptOrder::Sequence);
  CHECK(decoded.cells == cells);
  // Read as order 2, the same stream is other cells, or refused: the order
  // field decides how it decodes.
  std::vector<std::uint8_t> as_order_2 = old_payload;
  as_order_2[2] = 2;  // after the varint 600 (two bytes)
  bool differs = true;
  try {
    differs = sspc::engine::decode_kept_points(as_order_2, "order 2").cells != cells;
  } catch (const sspc::Error&) {
  }
  CHECK(differs);
  // Today's encoder writes order 2 for the same points, and decodes them alike.
  const auto kept = sspc::engine::encode_kept_points(p, h, xyz, KeptOrder::Sequence);
  REQUIRE(kept.streams.size() > 2);
  CHECK(kept.streams[2] == 2);
  CHECK(sspc::engine::decode_kept_points(kept.streams, "order 2").cells == cells);
}
