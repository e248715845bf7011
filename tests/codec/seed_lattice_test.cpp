// Seed cells through the lattice point coder (parameters "SPP7"): exact
// round trips, a surface's seeds in fewer bytes than as Morton gaps, and
// damaged payloads that throw a decoding error or decode in order.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/codec/tile_streams.hpp"
#include "engine/geometry/morton.hpp"
#include "tests/codec/codec_test_support.hpp"
#include "tests/codec/tile_streams_test_support.hpp"

namespace {

using sspc::Error;
using sspc::engine::CodecParameters;
using sspc::engine::decode_tile_streams;
using sspc::engine::encode_tile_streams;
using sspc::engine::SeedRecord;
using sspc::test::CloudRng;
using sspc::test::coarse_step_parameters;
using sspc::test::content;
using sspc::test::decodes;
using sspc::test::decoding_code;
using sspc::test::morton_ascending;
using sspc::test::require_in_range;
using sspc::test::require_round_trip;

}  // namespace

namespace {

// Parameters "SPP7": the seed cells go through the lattice point coder.
CodecParameters seed_lattice_parameters() {
  CodecParameters p = sspc::test::test_parameters();
  p.seed_cells_by_lattice = true;
  return p;
}

// Seeds as dart throwing leaves them on a gently sloped plane: about one
// per 8 x 8 cells (the radius, at a seed step of R/8), each off its slot by
// a few cells, in Morton order.
std::vector<SeedRecord> seeds_on_a_plane(CodecParameters p, CloudRng& rng) {
  std::vector<sspc::engine::SeedCell> cells;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i)
      cells.push_back({1000 + 8 * i + static_cast<std::int32_t>(rng.below(3)),
                       2000 + 8 * j + static_cast<std::int32_t>(rng.below(3)), 3000 + (i + j) / 4});
  std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) {
    return sspc::engine::morton_code(a) < sspc::engine::morton_code(b);
  });
  std::vector<SeedRecord> records = sspc::test::random_records(cells.size(), p, rng);
  for (std::size_t i = 0; i < cells.size(); ++i) records[i].cell = cells[i];
  return records;
}

}  // namespace

TEST_CASE("seed cells as a lattice round-trip, and a surface's seeds cost less than as gaps",
          "[codec][tile_streams]") {
  CloudRng rng(79);
  const CodecParameters tree = seed_lattice_parameters();
  const CodecParameters gaps = sspc::test::test_parameters();
  for (std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{17}, std::size_t{1000}})
    require_round_trip(sspc::test::random_records(n, tree, rng), tree);
  require_round_trip(sspc::test::random_records(2000, coarse_step_parameters(), rng, 16), [] {
    CodecParameters p = coarse_step_parameters();
    p.seed_cells_by_lattice = true;
    return p;
  }());
  const std::vector<SeedRecord> plane = seeds_on_a_plane(tree, rng);
  require_round_trip(plane, tree);
  const auto seeds = static_cast<int>(sspc::engine::TileStream::Seeds);
  const auto as_tree = encode_tile_streams(content(plane), tree).stream_bytes;
  const auto as_gaps = encode_tile_streams(content(plane), gaps).stream_bytes;
  CAPTURE(as_tree[seeds], as_gaps[seeds]);
  CHECK(10 * as_tree[seeds] < 9 * as_gaps[seeds]);
  // The other streams do not change with how the seeds go.
  for (int s = 0; s < sspc::engine::kTileStreamCount; ++s)
    if (s != seeds) CHECK(as_tree[s] == as_gaps[s]);
}

TEST_CASE("damaged seed lattices throw a decoding error or decode in Morton order", "[codec][tile_streams]") {
  CloudRng rng(80);
  const CodecParameters p = seed_lattice_parameters();
  const auto payload = encode_tile_streams(content(seeds_on_a_plane(p, rng)), p).payload;
  for (std::size_t cut = 0; cut < payload.size(); cut += 7) {
    const std::vector<std::uint8_t> shorter(payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(cut));
    CHECK_FALSE(decodes(shorter, p));
  }
  for (std::size_t byte = 0; byte < payload.size(); byte += 3) {
    std::vector<std::uint8_t> damaged = payload;
    damaged[byte] ^= static_cast<std::uint8_t>(1u << (byte % 8));
    std::vector<SeedRecord> records;
    try {
      records = decode_tile_streams(damaged, p, "damaged tile").records;
    } catch (const Error& e) {
      INFO("byte " << byte << ": " << e.what());
      CHECK(decoding_code(e.code()));
      continue;
    }
    INFO("byte " << byte);
    CHECK(morton_ascending(records));
    require_in_range(records, p);
  }
}
