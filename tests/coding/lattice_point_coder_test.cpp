#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "engine/coding/lattice_point_coder.hpp"
#include "engine/geometry/morton.hpp"
#include "error/error.hpp"
#include "tests/error_test_support.hpp"
#include "test_random.hpp"

using sspc::Error;
using sspc::ErrorCode;
using sspc::test::code_of;
using sspc::engine::LatticeCell;
using sspc::engine::LatticeMode;
using sspc::engine::RangeDecoder;
using sspc::engine::RangeEncoder;
using sspc::test::SplitMix64;

namespace {

using Bytes = std::vector<std::uint8_t>;
using Cells = std::vector<LatticeCell>;

std::uint64_t morton(const LatticeCell& c) { return sspc::engine::morton_encode(c[0], c[1], c[2]); }

Cells morton_sorted(Cells cells) {
  std::sort(cells.begin(), cells.end(),
            [](const LatticeCell& a, const LatticeCell& b) { return morton(a) < morton(b); });
  return cells;
}

// The cheaper mode, or the one given.
Bytes encode(const Cells& cells, int depth, std::optional<LatticeMode> mode = std::nullopt) {
  RangeEncoder enc;
  if (mode) {
    sspc::engine::encode_lattice_points(enc, cells, depth, *mode);
  } else {
    sspc::engine::encode_lattice_points(enc, cells, depth);
  }
  return enc.finish();
}

// As a caller decodes a stream that holds nothing else: every symbol, then
// the exact end.
Cells decode(const Bytes& bytes, std::size_t count, int depth) {
  RangeDecoder dec(bytes, "test lattice stream");
  Cells cells = sspc::engine::decode_lattice_points(dec, count, depth);
  if (!dec.at_exact_end()) dec.fail("stream length does not match its content");
  return cells;
}

void check_round_trip(const Cells& cells, int depth) {
  const Cells expected = morton_sorted(cells);
  for (const auto mode : {std::optional<LatticeMode>{}, std::optional{LatticeMode::OccupancyTree},
                          std::optional{LatticeMode::MortonGaps}}) {
    const Bytes bytes = encode(cells, depth, mode);
    REQUIRE(decode(bytes, cells.size(), depth) == expected);
  }
}

Cells random_cells(std::size_t n, int depth, std::uint64_t seed) {
  SplitMix64 rng(seed);
  const std::uint64_t side = std::uint64_t{1} << depth;
  Cells cells;
  std::vector<std::uint64_t> seen;
  while (cells.size() < n) {
    const LatticeCell c{static_cast<std::uint32_t>(rng.below(side)), static_cast<std::uint32_t>(rng.below(side)),
                        static_cast<std::uint32_t>(rng.below(side))};
    if (std::find(seen.begin(), seen.end(), morton(c)) != seen.end()) continue;
    seen.push_back(morton(c));
    cells.push_back(c);
  }
  return cells;
}

// The cells of a height field z = f(x, y) over a square of `side` cells,
// with the vertical steps filled so the surface is closed: a dense set.
Cells surface_cells(std::uint32_t side) {
  Cells cells;
  for (std::uint32_t x = 0; x < side; ++x) {
    for (std::uint32_t y = 0; y < side; ++y) {
      const auto z = static_cast<std::uint32_t>(side / 2 + (x * 3 + y * 5) / 16 % (side / 4));
      cells.push_back({x, y, z});
    }
  }
  return cells;
}

}  // namespace

TEST_CASE("an empty set codes to nothing at every depth", "[lattice]") {
  for (int depth = 0; depth <= 21; ++depth) {
    REQUIRE(encode({}, depth).empty());
    REQUIRE(decode({}, 0, depth).empty());
  }
}

TEST_CASE("one cell round-trips at every depth, at the corners and inside", "[lattice]") {
  for (int depth = 0; depth <= 21; ++depth) {
    const std::uint32_t top = (std::uint32_t{1} << depth) - 1;
    for (const LatticeCell c : {LatticeCell{0, 0, 0}, LatticeCell{top, top, top}, LatticeCell{top / 3, top, 0}}) {
      check_round_trip({c}, depth);
    }
  }
}

TEST_CASE("the two opposite corners of the cube round-trip", "[lattice]") {
  for (int depth = 1; depth <= 21; ++depth) {
    const std::uint32_t top = (std::uint32_t{1} << depth) - 1;
    check_round_trip({{top, top, top}, {0, 0, 0}}, depth);
    check_round_trip({{top, 0, 0}, {0, top, top}}, depth);
  }
}

TEST_CASE("all 8 children of the root and full small cubes round-trip", "[lattice]") {
  for (int depth = 1; depth <= 4; ++depth) {
    const std::uint32_t side = std::uint32_t{1} << depth;
    Cells cells;
    for (std::uint32_t z = side; z-- > 0;)
      for (std::uint32_t y = 0; y < side; ++y)
        for (std::uint32_t x = 0; x < side; ++x) cells.push_back({x, y, z});
    check_round_trip(cells, depth);
  }
}

TEST_CASE("random sets round-trip at every depth from 1 to 21", "[lattice]") {
  for (int depth = 1; depth <= 21; ++depth) {
    const std::uint64_t capacity = std::uint64_t{1} << (3 * std::min(depth, 4));
    for (const std::size_t n : {std::size_t{2}, std::size_t{37}, std::size_t{300}}) {
      const std::size_t count = static_cast<std::size_t>(std::min<std::uint64_t>(n, capacity / 2));
      check_round_trip(random_cells(count, depth, 1000 * depth + n), depth);
    }
  }
}

TEST_CASE("isolated pairs, clusters and lone cells mix in one tree", "[lattice]") {
  // Two cells in one otherwise empty region decline the direct coding of a
  // lone cell; far apart cells take it.
  Cells cells = {{512, 512, 512}, {513, 512, 512}, {3, 900, 17}, {1023, 0, 1023}};
  for (std::uint32_t i = 0; i < 64; ++i) cells.push_back({100 + i % 4, 200 + i / 4 % 4, 300 + i / 16});
  check_round_trip(cells, 10);
}

TEST_CASE("the decoder returns the cells in ascending Morton order", "[lattice]") {
  const Cells cells = random_cells(500, 12, 5);
  const Cells back = decode(encode(cells, 12), cells.size(), 12);
  REQUIRE(back.size() == cells.size());
  for (std::size_t i = 1; i < back.size(); ++i) REQUIRE(morton(back[i - 1]) < morton(back[i]));
}

TEST_CASE("the cheaper mode is chosen: gaps for sparse sets, the tree for surfaces", "[lattice]") {
  RangeEncoder sparse;
  REQUIRE(sspc::engine::encode_lattice_points(sparse, random_cells(200, 21, 9), 21) == LatticeMode::MortonGaps);
  const Cells surface = surface_cells(64);
  RangeEncoder dense;
  REQUIRE(sspc::engine::encode_lattice_points(dense, surface, 7) == LatticeMode::OccupancyTree);
  const std::size_t chosen = dense.finish().size();
  REQUIRE(chosen <= encode(surface, 7, LatticeMode::MortonGaps).size());
  REQUIRE(chosen == encode(surface, 7, LatticeMode::OccupancyTree).size());
  // A surface costs well under the 3 bits a cell of a plain octree leaf level.
  REQUIRE(8.0 * static_cast<double>(chosen) / static_cast<double>(surface.size()) < 2.0);
  check_round_trip(surface, 7);
}

TEST_CASE("lattice points follow earlier symbols in the same stream", "[lattice]") {
  const Cells cells = surface_cells(32);
  RangeEncoder enc;
  enc.encode_raw_bits(0x2A, 7);
  sspc::engine::encode_lattice_points(enc, cells, 6);
  enc.encode_raw_bits(0x15, 5);
  const Bytes bytes = enc.finish();
  RangeDecoder dec(bytes, "mixed");
  REQUIRE(dec.decode_raw_bits(7) == 0x2A);
  REQUIRE(sspc::engine::decode_lattice_points(dec, cells.size(), 6) == morton_sorted(cells));
  REQUIRE(dec.decode_raw_bits(5) == 0x15);
  REQUIRE(dec.at_exact_end());
}

TEST_CASE("the encoder refuses cells outside the cube, repeated cells and bad depths", "[lattice]") {
  RangeEncoder enc;
  REQUIRE(code_of([&] { sspc::engine::encode_lattice_points(enc, Cells{{0, 8, 0}}, 3); }) ==
          ErrorCode::InvalidArgument);
  REQUIRE(code_of([&] { sspc::engine::encode_lattice_points(enc, Cells{{1, 2, 3}, {1, 2, 3}}, 3); }) ==
          ErrorCode::InvalidArgument);
  REQUIRE(code_of([&] { sspc::engine::encode_lattice_points(enc, Cells{{0, 0, 0}}, 22); }) ==
          ErrorCode::InvalidArgument);
  REQUIRE(code_of([&] { sspc::engine::encode_lattice_points(enc, Cells{{0, 0, 0}}, -1); }) ==
          ErrorCode::InvalidArgument);
}

TEST_CASE("a wrong count fails in both modes", "[lattice]") {
  const Cells cells = random_cells(120, 9, 3);
  for (const auto mode : {LatticeMode::OccupancyTree, LatticeMode::MortonGaps}) {
    const Bytes bytes = encode(cells, 9, mode);
    for (const std::size_t count : {cells.size() - 1, cells.size() + 1, cells.size() / 2, 2 * cells.size()}) {
      REQUIRE(code_of([&] { decode(bytes, count, 9); }) == ErrorCode::Corrupted);
    }
  }
  // More cells than the cube holds.
  REQUIRE(code_of([&] { decode(encode(cells, 9), 9, 1); }) == ErrorCode::Corrupted);
  REQUIRE(code_of([&] { decode({}, 2, 0); }) == ErrorCode::Corrupted);
}

// The streams carry no redundancy (the container's checksums catch
// corruption): a cut may decode to another valid set, but never to the
// original, never to an invalid one, and nearly always it fails.
TEST_CASE("truncated streams fail cleanly or give another valid set", "[lattice]") {
  for (const auto mode : {LatticeMode::OccupancyTree, LatticeMode::MortonGaps}) {
    for (const int depth : {6, 14}) {
      const Cells cells = depth == 6 ? surface_cells(32) : random_cells(150, depth, 11);
      const Cells original = morton_sorted(cells);
      const Bytes bytes = encode(cells, depth, mode);
      std::size_t failed = 0;
      for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
        INFO("mode " << static_cast<int>(mode) << " depth " << depth << " cut " << cut << " of " << bytes.size());
        const Bytes head(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut));
        try {
          const Cells back = decode(head, cells.size(), depth);
          REQUIRE(back.size() == cells.size());
          REQUIRE(back != original);
          for (std::size_t i = 1; i < back.size(); ++i) REQUIRE(morton(back[i - 1]) < morton(back[i]));
        } catch (const Error& e) {
          REQUIRE(e.code() == ErrorCode::Corrupted);
          ++failed;
        }
      }
      REQUIRE(failed + 2 >= bytes.size());
    }
  }
}

TEST_CASE("garbage bytes fail cleanly, whatever the count and depth", "[lattice]") {
  SplitMix64 rng(77);
  for (int trial = 0; trial < 400; ++trial) {
    const int depth = 1 + static_cast<int>(rng.below(21));
    const std::uint64_t capacity = std::uint64_t{1} << (3 * std::min(depth, 7));
    const auto count = static_cast<std::size_t>(2 + rng.below(std::min<std::uint64_t>(capacity - 2, 5000)));
    const Bytes garbage = sspc::test::random_bytes(8 + rng.below(200), rng.next());
    REQUIRE(code_of([&] { decode(garbage, count, depth); }) == ErrorCode::Corrupted);
  }
}

TEST_CASE("a huge count with a short stream fails without allocating for it", "[lattice]") {
  const Bytes garbage = sspc::test::random_bytes(64, 5);
  for (const int depth : {15, 21}) {
    REQUIRE(code_of([&] { decode(garbage, std::size_t{1} << 40, depth); }) == ErrorCode::Corrupted);
  }
}
