#include "engine/codec/density_balance.hpp"

#include <algorithm>
#include <cmath>

#include "engine/codec/seed_record.hpp"

namespace sspc::engine {

std::int32_t balanced_density_level(std::int32_t level, std::size_t emitted, std::size_t stands_for) {
  if (emitted == 0) return level;
  if (stands_for == 0) return kMaxDensityLevel;
  const double ratio = static_cast<double>(emitted) / static_cast<double>(stands_for);
  const double step = std::round(0.5 * kDensitySteps * std::log2(ratio));
  return static_cast<std::int32_t>(
      std::clamp(level + step, double(kMinDensityLevel), double(kMaxDensityLevel)));
}

std::vector<std::size_t> points_stood_for(std::span<const std::size_t> seed_ends,
                                          std::span<const std::uint32_t> nearest) {
  std::vector<std::size_t> count(seed_ends.size(), 0);
  for (const std::uint32_t q : nearest) {
    if (q == kNoSurfacePoint) continue;
    // The first seed whose points end past q holds it.
    const auto it = std::upper_bound(seed_ends.begin(), seed_ends.end(), std::size_t{q});
    if (it != seed_ends.end()) ++count[static_cast<std::size_t>(it - seed_ends.begin())];
  }
  return count;
}

}  // namespace sspc::engine
