#include "engine/geometry/nearest_points.hpp"

namespace sspc::engine {

namespace {

// Reaches tried, in cells: a quarter cell reads one or two cells per axis
// and answers where the surface is sampled finer than the grid; each next
// one doubles, up to 32 cells (65^3 of them, mostly empty: a few
// milliseconds, where a tree over a merged scan costs a tenth of a
// second). Doubling wastes less on points found twice than a wider step
// would on points found once.
constexpr double kFirstReach = 0.25;
constexpr double kReachGrowth = 2;
constexpr double kLastReach = 32;

// What a search of `reach` cells costs, in points read: the cells it
// probes (an empty one costs about what a point does) and the points found.
double search_cost(double reach, std::size_t found) {
  const double side = 2 * reach + 1;
  return side * side * side + static_cast<double>(found);
}

}  // namespace

const PointKdTree& LazyKdTree::tree() {
  std::call_once(once_, [this] { tree_ = std::make_unique<PointKdTree>(xyz_); });
  return *tree_;
}

NearestPoints::NearestPoints(std::span<const double> xyz, const PointHashGrid& grid)
    : grid_(grid),
      own_tree_(std::make_unique<LazyKdTree>(xyz)),
      tree_(*own_tree_),
      budget_(tree_budget(grid)) {}

NearestPoints::NearestPoints(const PointHashGrid& grid, LazyKdTree& tree, double budget)
    : grid_(grid), tree_(tree), budget_(budget) {}

std::size_t NearestPoints::search(const double* query, std::size_t k, std::uint32_t* indices,
                                  double* squared_distances) {
  if (k == 0) return 0;
  // Once the grid's searches have cost the budget, a tree would have cost
  // less.
  const bool grid_pays = !use_tree_ && grid_cost_ <= budget_;
  // With k points within a reach, the k nearest are all within it.
  for (double reach = kFirstReach; grid_pays && reach <= kLastReach && grid_.size() >= k; reach *= kReachGrowth) {
    grid_cost_ += search_cost(reach, grid_.nearest_within(query, reach * grid_.cell_side(), k, found_));
    if (found_.size() >= k) {
      for (std::size_t j = 0; j < k; ++j) {
        indices[j] = found_[j].index;
        squared_distances[j] = found_[j].squared_distance;
      }
      return k;
    }
  }
  use_tree_ = true;
  return tree_.tree().knn_search(query, k, indices, squared_distances);
}

}  // namespace sspc::engine
