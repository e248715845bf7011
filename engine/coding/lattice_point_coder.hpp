#pragma once
// Lossless coding of a set of distinct cells of the integer cube
// [0, 2^depth)^3, for the points no surface patch represents (vegetation,
// poles, wires, sparse scan lines, outliers). Two modes, the cheaper kept
// per call and coded first as one raw bit:
// - an occupancy tree (engine/coding/occupancy_tree_coder.hpp), strong on
//   dense sets;
// - Morton gaps (engine/coding/gap_model.hpp), cheap on very sparse sets.
// The caller codes the count and the depth elsewhere, and after its last
// symbol checks RangeDecoder::at_exact_end(): only that tells a gap stream
// decoded with too small a count from a whole one.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/coding/range_coder.hpp"

namespace sspc::engine {

// x, y, z, each in [0, 2^depth).
using LatticeCell = std::array<std::uint32_t, 3>;

enum class LatticeMode : int { OccupancyTree = 0, MortonGaps = 1 };

constexpr int kMaxLatticeDepth = 21;
constexpr std::uint32_t kMaxLatticeCoordinate = (std::uint32_t{1} << kMaxLatticeDepth) - 1;

// Codes `cells` (distinct, any order; depth in [0, 21]) into `encoder` with
// the cheaper mode, and returns it. An empty set, or depth 0, codes nothing.
// Throws InvalidArgument on a bad depth, a coordinate outside the cube or a
// repeated cell. The encoder's earlier output is copied once per mode.
LatticeMode encode_lattice_points(RangeEncoder& encoder, std::span<const LatticeCell> cells,
                                  int depth);

// The same with the mode imposed (to measure each one).
void encode_lattice_points(RangeEncoder& encoder, std::span<const LatticeCell> cells, int depth,
                           LatticeMode mode);

// Exactly `count` distinct cells, in ascending Morton order (x in bit 0).
// Fails (Corrupted, naming the decoder's context) when the stream gives more
// or fewer cells, a cell outside the cube or out of order, or when `count`
// cannot fit in the cube; allocates no more than `count` bounds.
std::vector<LatticeCell> decode_lattice_points(RangeDecoder& decoder, std::size_t count,
                                               int depth);

}  // namespace sspc::engine
