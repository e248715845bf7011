#include "engine/coding/lattice_point_coder.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "engine/coding/gap_model.hpp"
#include "engine/coding/occupancy_tree_coder.hpp"
#include "engine/geometry/morton.hpp"
#include "error/error.hpp"

namespace sspc::engine {
namespace {

static_assert(kMaxLatticeDepth == kMaxTreeDepth && kMaxLatticeDepth == kMortonBits);

void check_depth(int depth) {
  if (depth < 0 || depth > kMaxLatticeDepth) {
    throw Error(ErrorCode::InvalidArgument,
                "lattice points: depth " + std::to_string(depth) + " outside [0, 21]");
  }
}

// Least significant digit first, over the 3 * depth bits a code has: a few
// passes over memory instead of the n log n comparisons of std::sort.
void radix_sort(std::vector<std::uint64_t>& codes, int depth) {
  constexpr int kDigitBits = 11;
  constexpr std::size_t kSmall = 4096;
  if (codes.size() < kSmall) {
    std::sort(codes.begin(), codes.end());
    return;
  }
  std::vector<std::uint64_t> scratch(codes.size());
  std::vector<std::size_t> start(std::size_t{1} << kDigitBits);
  for (int shift = 0; shift < 3 * depth; shift += kDigitBits) {
    std::fill(start.begin(), start.end(), 0);
    const auto digit = [shift](std::uint64_t code) {
      return static_cast<std::size_t>((code >> shift) & ((1u << kDigitBits) - 1));
    };
    for (const std::uint64_t code : codes) ++start[digit(code)];
    std::size_t at = 0;
    for (std::size_t& s : start) at += std::exchange(s, at);
    for (const std::uint64_t code : codes) scratch[start[digit(code)]++] = code;
    codes.swap(scratch);
  }
}

// Sorted Morton codes of the cells; throws on a cell outside the cube or a
// repeated one.
std::vector<std::uint64_t> sorted_codes(std::span<const LatticeCell> cells, int depth) {
  const std::uint32_t side = std::uint32_t{1} << depth;
  std::vector<std::uint64_t> codes;
  codes.reserve(cells.size());
  for (const LatticeCell& c : cells) {
    if (c[0] >= side || c[1] >= side || c[2] >= side) {
      throw Error(ErrorCode::InvalidArgument,
                  "lattice points: cell (" + std::to_string(c[0]) + ", " + std::to_string(c[1]) +
                      ", " + std::to_string(c[2]) + ") outside a cube of side 2^" +
                      std::to_string(depth));
    }
    codes.push_back(morton_encode(c[0], c[1], c[2]));
  }
  radix_sort(codes, depth);
  if (std::adjacent_find(codes.begin(), codes.end()) != codes.end()) {
    throw Error(ErrorCode::InvalidArgument, "lattice points: a cell is given twice");
  }
  return codes;
}

void encode_gaps(RangeEncoder& encoder, std::span<const std::uint64_t> codes) {
  GapModel gaps;
  std::uint64_t next = 0;  // the smallest code the next cell may have
  for (const std::uint64_t code : codes) {
    gaps.encode(encoder, code - next);
    next = code + 1;
  }
}

std::vector<std::uint64_t> decode_gaps(RangeDecoder& decoder, std::size_t count, int depth) {
  constexpr std::size_t kOverrunCheckPeriod = 1024;
  // Grown as cells decode: a corrupt stream fails long before a large
  // count is reached.
  constexpr std::size_t kReserveLimit = std::size_t{1} << 16;
  GapModel gaps;
  std::vector<std::uint64_t> codes;
  codes.reserve(std::min(count, kReserveLimit));
  std::uint64_t next = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint64_t code = next + gaps.decode(decoder, "lattice cell");
    // Both terms are below 2^63, so the sum cannot wrap.
    if ((code >> (3 * depth)) != 0) decoder.fail("lattice cell gap leaves the cube");
    codes.push_back(code);
    next = code + 1;
    if (i % kOverrunCheckPeriod == 0 && decoder.overrun()) decoder.fail("lattice gaps end early");
  }
  return codes;
}

void encode_mode(RangeEncoder& encoder, std::span<const std::uint64_t> codes, int depth,
                 LatticeMode mode) {
  encoder.encode_raw_bits(static_cast<std::uint64_t>(mode), 1);
  if (mode == LatticeMode::OccupancyTree) {
    encode_occupancy_tree(encoder, codes, depth);
  } else {
    encode_gaps(encoder, codes);
  }
}

std::size_t finished_size(const RangeEncoder& encoder) { return RangeEncoder(encoder).finish().size(); }

}  // namespace

LatticeMode encode_lattice_points(RangeEncoder& encoder, std::span<const LatticeCell> cells,
                                  int depth) {
  check_depth(depth);
  const std::vector<std::uint64_t> codes = sorted_codes(cells, depth);
  if (codes.empty() || depth == 0) return LatticeMode::OccupancyTree;
  RangeEncoder tree = encoder;
  encode_mode(tree, codes, depth, LatticeMode::OccupancyTree);
  RangeEncoder gaps = encoder;
  encode_mode(gaps, codes, depth, LatticeMode::MortonGaps);
  const bool gaps_smaller = finished_size(gaps) < finished_size(tree);
  encoder = std::move(gaps_smaller ? gaps : tree);
  return gaps_smaller ? LatticeMode::MortonGaps : LatticeMode::OccupancyTree;
}

void encode_lattice_points(RangeEncoder& encoder, std::span<const LatticeCell> cells, int depth,
                           LatticeMode mode) {
  check_depth(depth);
  const std::vector<std::uint64_t> codes = sorted_codes(cells, depth);
  if (codes.empty() || depth == 0) return;
  encode_mode(encoder, codes, depth, mode);
}

std::vector<LatticeCell> decode_lattice_points(RangeDecoder& decoder, std::size_t count,
                                               int depth) {
  check_depth(depth);
  if (count == 0) return {};
  // 8^depth cells fit in the cube; count <= 2^63 is always representable.
  if (depth < kMaxLatticeDepth && (static_cast<std::uint64_t>(count) - 1) >> (3 * depth) != 0) {
    decoder.fail(std::to_string(count) + " lattice cells do not fit in a cube of side 2^" +
                 std::to_string(depth));
  }
  if (depth == 0) return {LatticeCell{0, 0, 0}};
  const auto mode = static_cast<LatticeMode>(decoder.decode_raw_bits(1));
  const std::vector<std::uint64_t> codes = mode == LatticeMode::OccupancyTree
                                               ? decode_occupancy_tree(decoder, count, depth)
                                               : decode_gaps(decoder, count, depth);
  std::vector<LatticeCell> cells(codes.size());
  for (std::size_t i = 0; i < codes.size(); ++i) {
    cells[i] = {morton_compact(codes[i]), morton_compact(codes[i] >> 1),
                morton_compact(codes[i] >> 2)};
  }
  return cells;
}

}  // namespace sspc::engine
