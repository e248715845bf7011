#include "engine/coding/occupancy_contexts.hpp"

#include <cmath>

namespace sspc::engine {

OccupancyContexts::OccupancyContexts()
    : neighbourhood_(kLayout.neighbourhood[8]),
      planar_(kLayout.planar[8]),
      lateral_(kLayout.lateral[8]),
      parent_(256 * 8 * 8 * kSiblingClasses),
      shared_(std::size_t{2} * 4 * kBuckets * kBuckets) {
  // Buckets are even steps of the log-odds over [-8, 8]: the estimates that
  // matter most are the confident ones near 0 and 1.
  constexpr double kSpan = 8.0;
  for (std::size_t e = 0; e < bucket_.size(); ++e) {
    const double p = (static_cast<double>(e) + 0.5) / static_cast<double>(bucket_.size());
    const double log_odds = std::log(p / (1.0 - p));
    const double at = (log_odds + kSpan) / (2 * kSpan) * kBuckets;
    bucket_[e] = static_cast<std::uint8_t>(std::clamp(static_cast<int>(at), 0, kBuckets - 1));
  }
}

}  // namespace sspc::engine
