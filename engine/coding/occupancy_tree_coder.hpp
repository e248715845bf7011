#pragma once
// Lossless coding of distinct lattice cells as an occupancy tree (octree).
//
// From the root cube of side 2^depth, every node codes which of its 8
// children hold cells, as 8 adaptive binary decisions (engine/coding/
// occupancy_contexts.hpp; the last is implied when the first 7 are empty).
// The tree is walked breadth first, each level in Morton order: a node then
// knows which of its 6 face neighbours at its own level are occupied, on the
// far sides too, and the child occupancy of the neighbours before it, which
// a depth-first walk would not give. A node with no occupied face neighbour
// and at least 2 levels below it first codes one flag, "holds a single
// cell" (adaptive per level); if set, the cell's remaining 3 bits per level
// follow raw and the node is not split. Both sides derive the neighbours of
// a level from those of the level above (a child's neighbour is a sibling
// or a child of its parent's neighbour), so memory is a few tens of bytes
// per node of two levels. Encoder and decoder run the same traversal.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/coding/range_coder.hpp"

namespace sspc::engine {

// Deepest tree: 3 * 21 bits fill a 63-bit Morton code.
constexpr int kMaxTreeDepth = 21;

// `codes`: Morton codes of distinct cells, strictly ascending, each below
// 8^depth; depth in [0, 21]. Nothing is coded for an empty set or depth 0.
void encode_occupancy_tree(RangeEncoder& encoder, std::span<const std::uint64_t> codes,
                           int depth);

// The `count` Morton codes, ascending. A stream that would give more or fewer
// cells fails (Corrupted, naming the decoder's context); no allocation
// exceeds what `count` bounds.
std::vector<std::uint64_t> decode_occupancy_tree(RangeDecoder& decoder, std::size_t count,
                                                 int depth);

}  // namespace sspc::engine
