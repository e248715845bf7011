#include "engine/codec/seed_separation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "engine/codec/cell_bucket_key.hpp"

namespace sspc::engine {

double min_seed_separation_cells(double radius, double seed_step) {
  return radius / seed_step - 2;
}

std::optional<std::size_t> find_crowded_seed(std::span<const SeedRecord> records, double min_cells) {
  if (!(min_cells > 1)) return std::nullopt;  // distinct cells are all a tile can hold then
  // Cells are 32-bit on each axis, so no two lie this far apart: every seed
  // after the first is crowded. (A file's R over its seed step may be this
  // large, or infinite, and would not fit the buckets' integers.)
  constexpr double kFartherThanAnyCells = 1e10;
  if (!(min_cells < kFartherThanAnyCells)) return records.size() > 1 ? std::optional<std::size_t>(1) : std::nullopt;
  // Two seeds closer than min_cells differ by less than that on each axis,
  // so by at most one bucket of side ceil(min_cells): 27 buckets hold every
  // earlier seed that could crowd a new one. Seeds min_cells apart fill a
  // bucket with a few at most, so the scan stays linear in the records; it
  // stops at the first crowded one.
  const auto side = static_cast<std::int64_t>(std::ceil(min_cells));
  const double min_sq = min_cells * min_cells;
  constexpr std::uint32_t kNone = ~std::uint32_t{0};
  std::unordered_map<std::uint64_t, std::uint32_t> latest;  // bucket -> its last seed so far
  latest.reserve(records.size());
  std::vector<std::uint32_t> before(records.size(), kNone);  // the seed before it in its bucket
  for (std::uint32_t i = 0; i < records.size(); ++i) {
    const SeedCell& c = records[i].cell;
    const std::int64_t b[3] = {c[0] / side, c[1] / side, c[2] / side};
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = latest.find(cell_bucket_key(b[0] + dx, b[1] + dy, b[2] + dz));
          if (it == latest.end()) continue;
          for (std::uint32_t j = it->second; j != kNone; j = before[j]) {
            const SeedCell& o = records[j].cell;
            const double d[3] = {double(o[0]) - c[0], double(o[1]) - c[1], double(o[2]) - c[2]};
            if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < min_sq) return i;
          }
        }
    const auto [it, fresh] = latest.try_emplace(cell_bucket_key(b[0], b[1], b[2]), i);
    if (!fresh) before[i] = std::exchange(it->second, i);
  }
  return std::nullopt;
}

}  // namespace sspc::engine
