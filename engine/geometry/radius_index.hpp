#pragma once
// Points for queries of one radius: "is any point within r" and "the
// nearest point within r". Both answers are exact whichever structure
// holds the points; the structure only sets the cost:
// - a hash grid of cells 2 r wide (point_hash_grid.hpp), cheapest while its
//   cells hold a few points each;
// - a k-d tree over the same points once the grid's occupied cells hold
//   more than kCrowdedCellPoints on average. A grid query reads a cell's
//   points whole (nearest) or in cell order until one is near enough (any),
//   so its cost grows with r^2 over a surface, where the tree's follows the
//   distance to the point it finds.
// The encoder asks these of the input and of its decoded surface at the
// direct error, which grows as --error does while the spacing of both
// stays (the input's) or follows R (the surface's, the square root of
// --error up to 8x): at 128x kitti's noise a cell held thousands of points.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <memory_resource>
#include <optional>
#include <span>
#include <vector>

#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/point_hash_grid.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

class RadiusIndex {
 public:
  // Measured on kitti-000000 and bunny-scans-merged from 1x to 8x their
  // noise (docs/results.md, 2026-12-24): the default's cells hold 3 to 8
  // points, where the grid is as fast or faster; at 2x and 4x the noise a
  // bound of 16 was faster than 6 and 64 (kitti 4x: 274 against 298 and
  // 345 ms), and at 8x (about 40 points) the tree halves kitti's encode.
  static constexpr double kCrowdedCellPoints = 16;

  // xyz: 3*N doubles, which must outlive the index. radius (> 0): what the
  // queries ask. run: how the grid's build passes run. memory: where the
  // grid's arrays come from (PointHashGrid).
  RadiusIndex(std::span<const double> xyz, double radius, const PieceRunner& run = {},
              std::pmr::memory_resource* memory = std::pmr::get_default_resource());
  // The points of all parts, numbered part after part, copied.
  RadiusIndex(std::span<const std::span<const double>> parts, double radius, const PieceRunner& run = {},
              std::pmr::memory_resource* memory = std::pmr::get_default_resource());

  std::size_t size() const { return grid_.size(); }
  // Whether the k-d tree answers (the grid's cells are crowded).
  bool uses_tree() const { return tree_ != nullptr; }

  // For a run of queries near one another (PointHashGrid::QueryCache); the
  // tree needs none.
  using QueryCache = PointHashGrid::QueryCache;

  // Whether any point lies within `radius` (inclusive) of `query`.
  bool any_within(const double* query, double radius, QueryCache& cache) const;
  bool any_within(const double* query, double radius) const {
    QueryCache cache;
    return any_within(query, radius, cache);
  }
  // The nearest point within `radius` (inclusive), of equally near ones the
  // one of smallest index.
  std::optional<Neighbour> nearest_within(const double* query, double radius, QueryCache& cache) const;
  std::optional<Neighbour> nearest_within(const double* query, double radius) const {
    QueryCache cache;
    return nearest_within(query, radius, cache);
  }

 private:
  void choose_structure();

  PointHashGrid grid_;
  // The points in the grid's numbering for the tree, when the grid holds
  // them in its cell order only (built over parts).
  std::vector<double> tree_points_;
  std::unique_ptr<PointKdTree> tree_;  // when crowded
};

}  // namespace sspc::engine
