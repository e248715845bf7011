#pragma once
// Lossless coding of distinct lattice cells as an occupancy tree (octree):
// from the root cube of side 2^depth, each node codes which of its 8
// children hold cells, level by level in Morton order, so that every node
// sees the final occupancy of its face neighbours at its own level and the
// child occupancy of the neighbours before it. An isolated node may instead
// code its one cell directly. Encoder and decoder run the same traversal.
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
