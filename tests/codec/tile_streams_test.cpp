// Tile streams: exact round trips of random seed records, and payloads that
// are cut, flipped, padded or declare impossible counts, which must raise
// sspc::Error with a decoding code and nothing worse.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "engine/codec/tile_streams.hpp"
#include "engine/coding/byte_stream.hpp"
#include "engine/geometry/point_hash_grid.hpp"
#include "tests/backwards_runner.hpp"
#include "tests/codec/codec_test_support.hpp"
#include "tests/codec/tile_streams_test_support.hpp"

namespace {

using sspc::Error;
using sspc::ErrorCode;
using sspc::engine::CodecParameters;
using sspc::engine::decode_tile_streams;
using sspc::engine::encode_tile_streams;
using sspc::engine::EncodedTile;
using sspc::engine::DirectCell;
using sspc::engine::SeedRecord;
using sspc::engine::TileContent;
using sspc::test::CloudRng;
using sspc::test::content;
using sspc::test::require_round_trip;
using sspc::test::require_in_range;
using sspc::test::morton_ascending;
using sspc::test::decoding_code;
using sspc::test::decodes;
using sspc::test::coarse_step_parameters;

// A payload head with no direct points: seed count, direct count, sizes.
std::vector<std::uint8_t> head(std::uint64_t seeds, std::vector<std::uint64_t> sizes,
                               std::vector<std::uint64_t> direct = {0}) {
  sspc::engine::ByteWriter w;
  w.write_varint(seeds);
  for (std::uint64_t d : direct) w.write_varint(d);
  for (std::uint64_t s : sizes) w.write_varint(s);
  return w.take();
}

}  // namespace

TEST_CASE("random records round-trip exactly", "[codec][tile_streams]") {
  CloudRng rng(71);
  const CodecParameters p = sspc::test::test_parameters();
  for (std::size_t n : {std::size_t{2}, std::size_t{17}, std::size_t{1000}, std::size_t{3000}})
    require_round_trip(sspc::test::random_records(n, p, rng), p);
}


TEST_CASE("dense neighbouring cells round-trip exactly", "[codec][tile_streams]") {
  // The smallest gaps between Morton codes.
  CloudRng rng(72);
  const CodecParameters p = coarse_step_parameters();
  require_round_trip(sspc::test::random_records(2000, p, rng, 16), p);
}

TEST_CASE("seeds packed closer than the radius are refused on both sides", "[codec][tile_streams]") {
  CloudRng rng(78);
  const CodecParameters p = sspc::test::test_parameters();  // seed step R/8
  const auto crowded = sspc::test::random_records(2000, p, rng, 16);
  try {
    encode_tile_streams(content(crowded), p);
    FAIL("the encoder wrote crowded seeds");
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::Internal);
  }
  // The seeds stream does not depend on the seed step, so a payload
  // written under a coarse step is a hostile one under R/8.
  const auto payload = encode_tile_streams(content(crowded), coarse_step_parameters()).payload;
  try {
    decode_tile_streams(payload, p, "hostile tile");
    FAIL("crowded seeds decoded");
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::Corrupted);
    CHECK(std::string(e.what()).find("hostile tile") != std::string::npos);
    CHECK(std::string(e.what()).find("closer than the radius") != std::string::npos);
  }
}

TEST_CASE("zero and one record round-trip", "[codec][tile_streams]") {
  CloudRng rng(73);
  const CodecParameters p = sspc::test::test_parameters();
  require_round_trip(std::vector<SeedRecord>{}, p);
  for (int k = 0; k < 20; ++k) require_round_trip(sspc::test::random_records(1, p, rng), p);
}

TEST_CASE("extreme cells round-trip", "[codec][tile_streams]") {
  const CodecParameters p = sspc::test::test_parameters();
  constexpr std::int32_t kTop = (1 << 21) - 1;
  std::vector<SeedRecord> records(3);
  records[0].cell = {0, 0, 0};
  records[1].cell = {kTop, 0, 0};
  records[2].cell = {kTop, kTop, kTop};  // Morton code 2^63 - 1
  require_round_trip(records, p);
  std::vector<SeedRecord> last(1);
  last[0].cell = {kTop, kTop, kTop};
  require_round_trip(last, p);
}

TEST_CASE("records round-trip under every parameter shape", "[codec][tile_streams]") {
  CloudRng rng(74);
  for (auto [normal_bits, angle_bits, atoms] :
       {std::tuple{1, 0, 1}, std::tuple{12, 12, 1024}, std::tuple{4, 3, 7}, std::tuple{8, 0, 256}}) {
    CodecParameters p = sspc::test::test_parameters(atoms);
    p.normal_bits = normal_bits;
    p.angle_bits = angle_bits;
    INFO("normal bits " << normal_bits << ", angle bits " << angle_bits << ", atoms " << atoms);
    require_round_trip(sspc::test::random_records(300, p, rng), p);
  }
}

TEST_CASE("encoding is deterministic", "[codec][tile_streams]") {
  CloudRng rng(75);
  const CodecParameters p = sspc::test::test_parameters();
  const auto records = sspc::test::random_records(500, p, rng);
  CHECK(encode_tile_streams(content(records), p).payload == encode_tile_streams(content(records), p).payload);
}

TEST_CASE("streams coded at once on threads give the bytes of streams coded in turn", "[codec][tile_streams]") {
  CloudRng rng(80);
  const CodecParameters p = sspc::test::test_parameters();
  const TileContent c = content(sspc::test::random_records(500, p, rng),
                                sspc::test::random_direct_cells(300, 1000, 4096, rng));
  std::size_t runs = 0;
  CHECK(encode_tile_streams(c, p, sspc::test::backwards_on_threads(runs)).payload == encode_tile_streams(c, p).payload);
  CHECK(runs == 2);  // the records' streams beside the direct points, and the five record streams
}

TEST_CASE("every truncation of a payload throws a decoding error", "[codec][tile_streams]") {
  CloudRng rng(76);
  const CodecParameters p = sspc::test::test_parameters();
  const auto payload = encode_tile_streams(content(sspc::test::random_records(40, p, rng)), p).payload;
  REQUIRE(payload.size() > 100);
  for (std::size_t n = 0; n < payload.size(); ++n) {
    INFO("prefix of " << n << " bytes");
    REQUIRE_FALSE(decodes({payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(n)}, p));
  }
}

TEST_CASE("bit flips never crash and rarely decode", "[codec][tile_streams]") {
  CloudRng rng(77);
  const CodecParameters p = sspc::test::test_parameters();
  const auto records = sspc::test::random_records(30, p, rng);
  const auto payload = encode_tile_streams(content(records), p).payload;
  std::size_t decoded = 0, trials = 0;
  for (std::size_t byte = 0; byte < payload.size(); ++byte)
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> damaged = payload;
      damaged[byte] ^= static_cast<std::uint8_t>(1u << bit);
      INFO("byte " << byte << " bit " << bit);
      decoded += decodes(damaged, p);
      ++trials;
    }
  // A flip inside a range-coded stream can land on another valid record set;
  // the exact-end check must still catch the large majority.
  INFO(decoded << " of " << trials << " flipped payloads decoded");
  CHECK(decoded * 10 < trials);
}

// The seeds stream codes gaps between Morton codes; a gap that carried the
// code past 2^63 - 1 would lose its top bit in the 63 bits a cell holds and
// put the decoded cells out of order, so it must be refused.
TEST_CASE("decoded seed cells ascend strictly in Morton order",
          "[codec][tile_streams]") {
  CloudRng rng(77);
  const CodecParameters p = sspc::test::test_parameters();
  const auto payload = encode_tile_streams(content(sspc::test::random_records(30, p, rng)), p).payload;
  for (std::size_t byte = 0; byte < payload.size(); ++byte)
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> damaged = payload;
      damaged[byte] ^= static_cast<std::uint8_t>(1u << bit);
      std::vector<SeedRecord> records;
      try {
        records = decode_tile_streams(damaged, p, "damaged tile").records;
      } catch (const Error&) {
        continue;
      }
      INFO("byte " << byte << " bit " << bit);
      CHECK(morton_ascending(records));
    }
}

TEST_CASE("a byte after the last stream is rejected as corrupted", "[codec][tile_streams]") {
  CloudRng rng(78);
  const CodecParameters p = sspc::test::test_parameters();
  auto payload = encode_tile_streams(content(sspc::test::random_records(10, p, rng)), p).payload;
  payload.push_back(0);
  CHECK(sspc::test::code_of([&] { decode_tile_streams(payload, p, "t"); }) ==
        ErrorCode::Corrupted);
}

TEST_CASE("declared counts and sizes are checked before use", "[codec][tile_streams]") {
  const CodecParameters p = sspc::test::test_parameters();
  auto code = [&](const std::vector<std::uint8_t>& bytes) {
    return sspc::test::code_of([&] { decode_tile_streams(bytes, p, "t"); });
  };
  CHECK(code({}) == ErrorCode::Truncated);
  // More seeds than a tile may hold.
  CHECK(code(head(sspc::engine::kMaxSeedsPerTile + 1, {0, 0, 0, 0, 0, 0})) == ErrorCode::LimitExceeded);
  // A stream larger than the whole payload.
  CHECK(code(head(1, {1000, 0, 0, 0, 0, 0})) == ErrorCode::LimitExceeded);
  // A stream that fits the payload but not the bytes left after the head.
  CHECK(code(head(1, {3, 0, 0, 0, 0, 0})) == ErrorCode::Truncated);
  // Seeds declared, streams empty.
  const ErrorCode empty_streams = code(head(5, {0, 0, 0, 0, 0, 0}));
  CHECK(decoding_code(empty_streams));
  // A head cut inside the stream sizes.
  CHECK(code(head(5, {0, 0})) == ErrorCode::Truncated);
  // More direct points than a tile may hold; a window past the largest cell
  // or deeper than 21 levels.
  CHECK(code(head(0, {0, 0, 0, 0, 0, 0}, {sspc::engine::kMaxDirectPointsPerTile + 1})) ==
        ErrorCode::LimitExceeded);
  CHECK(code(head(0, {0, 0, 0, 0, 0, 0}, {1, sspc::engine::kMaxDirectCell + 1, 0, 0, 0})) ==
        ErrorCode::LimitExceeded);
  CHECK(code(head(0, {0, 0, 0, 0, 0, 0}, {1, 0, 0, 0, 22})) == ErrorCode::LimitExceeded);
  // Direct points declared, their stream empty.
  CHECK(decoding_code(code(head(0, {0, 0, 0, 0, 0, 0}, {3, 0, 0, 0, 4}))));
}

TEST_CASE("stream sizes are read from the head alone", "[codec][tile_streams]") {
  const CodecParameters p = sspc::test::test_parameters();
  CHECK(sspc::test::code_of([&] { sspc::engine::tile_stream_head({}, p, "t"); }) ==
        ErrorCode::Truncated);
  const auto bytes = head(7, {1, 2, 3, 4, 5, 6}, {9, 100, 200, 300, 5});
  const auto h = sspc::engine::tile_stream_head(bytes, p, "t");
  CHECK(h.seeds == 7);
  CHECK(h.direct.count == 9);
  CHECK(h.direct.window.offset == DirectCell{100, 200, 300});
  CHECK(h.direct.window.depth == 5);
  for (int s = 0; s < sspc::engine::kTileStreamCount; ++s) CHECK(h.sizes[s] == std::size_t(s + 1));
}

TEST_CASE("direct points round-trip in their window", "[codec][tile_streams]") {
  CloudRng rng(79);
  const CodecParameters p = sspc::test::test_parameters();
  for (std::uint64_t span : {std::uint64_t{1}, std::uint64_t{8}, std::uint64_t{1} << 21}) {
    const std::uint64_t base = rng.below(sspc::engine::kMaxDirectCell - span);
    INFO("span " << span << ", base " << base);
    require_round_trip(content(sspc::test::random_records(20, p, rng), sspc::test::random_direct_cells(500, base, span, rng)), p);
  }
  require_round_trip(content({}, {DirectCell{0, 0, 0}}), p);
  require_round_trip(content({}, {DirectCell{sspc::engine::kMaxDirectCell, 5, 0}}), p);
}

namespace {

// The direct content of a tile whose direct points are `xyz`: their cells
// and the points themselves, to be swept around the origin.
TileContent direct_content(const std::vector<double>& xyz, const CodecParameters& p) {
  sspc::engine::TileHeader header;
  header.origin = {-100, -100, -100};
  const sspc::engine::DirectLattice lattice(header, p.direct_step);
  TileContent c;
  for (std::size_t i = 0; i < xyz.size(); i += 3) c.direct_point_cells.push_back(lattice.cell_of(&xyz[i]));
  c.direct = c.direct_point_cells;
  sspc::engine::canonical_order(c.direct, sspc::engine::window_of(c.direct));
  c.direct_xyz = xyz;
  c.sensors.push_back({});
  return c;
}

CodecParameters sweep_parameters() {
  CodecParameters p = sspc::test::test_parameters();
  p.tile_radius_scales = p.direct_sweeps = true;
  p.direct_error = 0.02;
  p.direct_step = sspc::engine::direct_step_for(p.direct_error);
  return p;
}

}  // namespace

TEST_CASE("a sensor's frame goes as sweeps when the parameters allow them", "[codec][tile_streams]") {
  CodecParameters p = sweep_parameters();
  const std::vector<double> scan = sspc::test::ring_scan(16, 900, 0.01, 12);
  const TileContent in = direct_content(scan, p);
  const EncodedTile tile = encode_tile_streams(in, p);
  REQUIRE(tile.swept_points == tile.direct_points);
  const TileContent back = decode_tile_streams(tile.payload, p, "test tile");
  CHECK(back.direct.empty());
  REQUIRE(back.direct_xyz.size() == 3 * tile.direct_points);
  CHECK(back.direct_count() == tile.direct_points);
  CHECK(sspc::engine::tile_stream_head(tile.payload, p, "test tile").direct.count == tile.direct_points);
  const sspc::engine::PointHashGrid decoded(back.direct_xyz, p.direct_error);
  std::size_t missed = 0;
  for (std::size_t i = 0; i < scan.size(); i += 3) missed += !decoded.any_within(&scan[i], p.direct_error);
  CHECK(missed == 0);

  SECTION("parameters of version 4 keep the cells") {
    p.direct_sweeps = false;
    const EncodedTile cells = encode_tile_streams(in, p);
    CHECK(cells.swept_points == 0);
    CHECK(cells.payload.size() > tile.payload.size());
    CHECK(decode_tile_streams(cells.payload, p, "test tile").direct == in.direct);
  }
}

TEST_CASE("dense rings near the sensor go as cells and the sparse far ones as sweeps", "[codec][tile_streams]") {
  CodecParameters p = sweep_parameters();
  p.direct_error = 0.05;
  p.direct_step = sspc::engine::direct_step_for(p.direct_error);
  const std::vector<double> scan = sspc::test::ring_scan(32, 2000, 0.02, 3);
  const TileContent in = direct_content(scan, p);
  const EncodedTile tile = encode_tile_streams(in, p);
  const auto head = sspc::engine::tile_stream_head(tile.payload, p, "test tile");
  REQUIRE(head.direct.form == sspc::engine::DirectForm::Split);
  CHECK(tile.swept_points == head.direct.swept());
  const TileContent back = decode_tile_streams(tile.payload, p, "test tile");
  REQUIRE(back.direct.size() == head.direct.cells);
  REQUIRE(back.direct_xyz.size() == 3 * head.direct.swept());
  // Every point lies within the error of a decoded cell centre or swept point.
  sspc::engine::TileHeader header;
  header.origin = {-100, -100, -100};
  header.region_min = {-100, -100, -100};
  header.region_max = {100, 100, 100};
  const sspc::engine::DirectLattice lattice(header, p.direct_step);
  std::vector<double> decoded = back.direct_xyz;
  for (const DirectCell& c : back.direct) {
    double q[3];
    lattice.position(c, q);
    decoded.insert(decoded.end(), q, q + 3);
  }
  CHECK(sspc::test::farthest_from(scan, decoded) <= p.direct_error);
  // Smaller than either form alone.
  p.direct_sweeps = false;
  CHECK(tile.payload.size() < encode_tile_streams(in, p).payload.size());
}

TEST_CASE("a scatter far from any sensor keeps its lattice cells", "[codec][tile_streams]") {
  const CodecParameters p = sweep_parameters();
  CloudRng rng(13);
  std::vector<double> xyz;
  for (int i = 0; i < 3000; ++i) xyz.insert(xyz.end(), {rng.uniform(50, 51), rng.uniform(7, 8), rng.uniform(0, 0.2)});
  const TileContent in = direct_content(xyz, p);
  const EncodedTile tile = encode_tile_streams(in, p);
  CHECK(tile.swept_points == 0);
  const TileContent back = decode_tile_streams(tile.payload, p, "test tile");
  CHECK(back.direct == in.direct);
  CHECK(back.direct_xyz.empty());
}

TEST_CASE("parameters without a direct layer code five streams", "[codec][tile_streams]") {
  CloudRng rng(80);
  CodecParameters p = sspc::test::test_parameters();
  p.direct_error = p.direct_step = 0;
  REQUIRE(sspc::engine::tile_stream_count(p) == sspc::engine::kTileStreamCount - 1);
  require_round_trip(sspc::test::random_records(100, p, rng), p);
  // No direct count in the head: the first size follows the seed count.
  const auto h = sspc::engine::tile_stream_head(head(3, {11, 0, 0, 0, 0}, {}), p, "t");
  CHECK(h.seeds == 3);
  CHECK(h.sizes[0] == 11);
  CHECK_THROWS_AS(encode_tile_streams(content({}, {DirectCell{1, 2, 3}}), p), Error);
}

TEST_CASE("direct cells wider than one window are refused by the encoder", "[codec][tile_streams]") {
  const CodecParameters p = sspc::test::test_parameters();
  CHECK_THROWS_AS(encode_tile_streams(content({}, {DirectCell{0, 0, 0}, DirectCell{std::uint64_t{1} << 21, 0, 0}}), p),
                  Error);
}

TEST_CASE("stream names are distinct", "[codec][tile_streams]") {
  std::set<std::string> names;
  for (int s = 0; s < sspc::engine::kTileStreamCount; ++s)
    names.insert(sspc::engine::tile_stream_name(static_cast<sspc::engine::TileStream>(s)));
  CHECK(names.size() == sspc::engine::kTileStreamCount);
}

// The range checks inside the stream models run in both directions. On the
// encoding side a record outside the coded ranges (a density level the
// decoder would refuse, a normal cell past the grid, a zero coefficient
// level) is a caller's bug: sspc::Error, never a crash.
TEST_CASE("encoding an out-of-range density level throws instead of crashing",
          "[codec][tile_streams]") {
  const CodecParameters p = sspc::test::test_parameters();
  std::vector<SeedRecord> records(1);
  records[0].density_level = sspc::engine::kMinDensityLevel - 1;
  CHECK_THROWS_AS(encode_tile_streams(content(records), p), Error);
}

TEST_CASE("encoding an out-of-range normal cell throws instead of crashing",
          "[codec][tile_streams]") {
  const CodecParameters p = sspc::test::test_parameters();
  std::vector<SeedRecord> records(1);
  records[0].frame.normal_u = static_cast<std::uint16_t>(1u << p.normal_bits);
  CHECK_THROWS_AS(encode_tile_streams(content(records), p), Error);
}

TEST_CASE("encoding a zero coefficient level throws instead of crashing",
          "[codec][tile_streams]") {
  const CodecParameters p = sspc::test::test_parameters();
  std::vector<SeedRecord> records(1);
  records[0].code.atoms = {3};
  records[0].code.levels = {0};
  CHECK_THROWS_AS(encode_tile_streams(content(records), p), Error);
}
