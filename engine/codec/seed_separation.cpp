#include "engine/codec/seed_separation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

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
  // Two cells in one bucket of side `side` are at most sqrt(3)(side - 1) <
  // min_cells apart, so a valid tile has at most one seed per bucket and
  // the scan below visits a fixed number of buckets per seed.
  const std::int64_t side = std::max<std::int64_t>(1, static_cast<std::int64_t>(min_cells / std::sqrt(3.0)));
  const std::int64_t span = static_cast<std::int64_t>(std::ceil(min_cells / static_cast<double>(side)));
  const double min_sq = min_cells * min_cells;
  std::unordered_map<std::uint64_t, std::uint32_t> occupant;
  occupant.reserve(records.size());
  for (std::uint32_t i = 0; i < records.size(); ++i) {
    const SeedCell& c = records[i].cell;
    const std::int64_t b[3] = {c[0] / side, c[1] / side, c[2] / side};
    for (std::int64_t dz = -span; dz <= span; ++dz)
      for (std::int64_t dy = -span; dy <= span; ++dy)
        for (std::int64_t dx = -span; dx <= span; ++dx) {
          const auto it = occupant.find(cell_bucket_key(b[0] + dx, b[1] + dy, b[2] + dz));
          if (it == occupant.end()) continue;
          const SeedCell& o = records[it->second].cell;
          const double d[3] = {double(o[0]) - c[0], double(o[1]) - c[1], double(o[2]) - c[2]};
          if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < min_sq) return i;
        }
    occupant.emplace(cell_bucket_key(b[0], b[1], b[2]), i);
  }
  return std::nullopt;
}

}  // namespace sspc::engine
