#include "streaming/resource_plan.hpp"

#include <algorithm>
#include <string>

#include <tbb/info.h>

#include "error/error.hpp"

namespace sspc::streaming {

namespace {
constexpr std::uint64_t kBytesPerTilePoint = 192;
constexpr std::uint64_t kReserve = std::uint64_t{96} << 20;  // dictionary, buffers, code
constexpr std::uint64_t kMinTilePoints = std::uint64_t{1} << 16;
// Larger tiles save little (halo and border seeds are a few per cent at this
// size), make peak memory larger, and make a query of one tile slower.
constexpr std::uint64_t kMaxTilePoints = 1'000'000;
// Of kBytesPerTilePoint, what a tile's point grids and the copy of its
// decoded surface take at most.
constexpr std::uint64_t kKeptBytesPerTilePoint = 96;
}  // namespace

ResourcePlan plan_resources(std::uint64_t memory_budget, int threads, bool keep_freed_blocks) {
  ResourcePlan plan;
  plan.threads = threads > 0 ? threads : std::max(1, tbb::info::default_concurrency());
  plan.tokens = static_cast<std::size_t>(plan.threads);
  const std::uint64_t need = kReserve + plan.tokens * kMinTilePoints * kBytesPerTilePoint;
  if (memory_budget < need)
    throw Error(ErrorCode::InvalidArgument,
                "memory budget of " + std::to_string(memory_budget >> 20) + " MiB is below the " +
                    std::to_string((need >> 20) + 1) + " MiB that " + std::to_string(plan.tokens) +
                    " worker(s) need");
  const std::uint64_t per_token = (memory_budget - kReserve) / plan.tokens / kBytesPerTilePoint;
  plan.tile_points = std::clamp(per_token, kMinTilePoints, kMaxTilePoints);
  if (keep_freed_blocks) plan.kept_block_bytes = plan.tokens * plan.tile_points * kKeptBytesPerTilePoint;
  return plan;
}

}  // namespace sspc::streaming
