#pragma once
// How a memory budget becomes tile sizes and pipeline depth. The figures
// per point are what a tile costs while it is coded (input points, the grid
// over them, seeds, patches and codes; measured at about 55 bytes per point
// on city and object scans with a k-d tree, which the grid's copy of the
// coordinates raises by about 24), with room for the allocator and the halo.
#include <cstddef>
#include <cstdint>

namespace sspc::streaming {

inline constexpr std::uint64_t kDefaultMemoryBudget = std::uint64_t{1} << 30;

struct ResourcePlan {
  int threads = 1;                 // workers, resolved from 0 = all cores
  std::size_t tokens = 1;          // tiles in flight in the pipeline
  std::uint64_t tile_points = 0;   // most own points per tile
  // Freed large blocks the tile coder keeps for the next tiles
  // (streaming/large_block_cache.hpp): a share of what the tiles in flight
  // are budgeted, so that keeping them never takes more than coding did;
  // 0 when the job keeps none (CompressOptions::keep_freed_blocks).
  std::uint64_t kept_block_bytes = 0;
};

// Throws InvalidArgument when the budget cannot hold one smallest tile.
// keep_freed_blocks: whether the tile coder keeps freed blocks at all.
ResourcePlan plan_resources(std::uint64_t memory_budget, int threads, bool keep_freed_blocks);

}  // namespace sspc::streaming
