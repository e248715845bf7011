#include "engine/geometry/radius_index.hpp"

namespace sspc::engine {

RadiusIndex::RadiusIndex(std::span<const double> xyz, double radius, const PieceRunner& run,
                         std::pmr::memory_resource* memory)
    : grid_(xyz, radius, run, memory) {
  choose_structure();
}

RadiusIndex::RadiusIndex(std::span<const std::span<const double>> parts, double radius, const PieceRunner& run,
                         std::pmr::memory_resource* memory)
    : grid_(parts, radius, run, memory) {
  choose_structure();
}

void RadiusIndex::choose_structure() {
  const double occupied = static_cast<double>(grid_.occupied_cells());
  if (!(static_cast<double>(grid_.size()) > kCrowdedCellPoints * occupied)) return;
  std::span<const double> points = grid_.points();
  if (points.size() != 3 * grid_.size()) {
    tree_points_.resize(3 * grid_.size());
    grid_.copy_points(tree_points_);
    points = tree_points_;
  }
  tree_ = std::make_unique<PointKdTree>(points);
}

bool RadiusIndex::any_within(const double* query, double radius, QueryCache& cache) const {
  return tree_ ? tree_->any_within(query, radius) : grid_.any_within(query, radius, cache);
}

std::optional<Neighbour> RadiusIndex::nearest_within(const double* query, double radius, QueryCache& cache) const {
  if (tree_) {
    const auto found = tree_->nearest_within(query, radius);
    if (!found) return std::nullopt;
    return Neighbour{found->first, found->second};
  }
  return grid_.nearest_one(query, radius, cache);
}

}  // namespace sspc::engine
