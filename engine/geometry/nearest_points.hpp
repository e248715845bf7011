#pragma once
// Exact k nearest points from a PointHashGrid where they lie close, from a
// k-d tree where they do not. A tile's grid is built at the scale of its
// patches; the spacing samples drawn from it before that scale is settled
// mostly find their neighbours within a few cells, so the tree, whose build
// costs several times the grid's, is made only for a cloud with points that
// far from the rest (sparse scan lines, outliers), at the first one, or
// one whose cells hold so many points (the dense near field of a street
// scan) that the grid's answers have cost as much as a tree.
// One NearestPoints per thread; several may share one LazyKdTree.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/point_hash_grid.hpp"

namespace sspc::engine {

// A k-d tree over a grid's points, built by the first search that needs it.
class LazyKdTree {
 public:
  // xyz: the grid's points, 3*N doubles; must outlive this.
  explicit LazyKdTree(std::span<const double> xyz) : xyz_(xyz) {}
  const PointKdTree& tree();

 private:
  std::span<const double> xyz_;
  std::once_flag once_;
  std::unique_ptr<PointKdTree> tree_;
};

class NearestPoints {
 public:
  // What the grid's searches may cost, in points read, before a tree
  // would have cost less: a tree's build costs about as much as reading
  // every point a few dozen times (the merged bunny scan's, 362,272 points:
  // 42 ms of CPU, a tenth of its encode), so the grid answers until it has
  // read them all 16 times. One point far from the rest, whose search
  // reads every point once, then no longer decides.
  static double tree_budget(const PointHashGrid& grid) { return 16.0 * static_cast<double>(grid.size()); }

  // xyz: the grid's points, 3*N doubles; both must outlive this. The grid
  // answers until its searches have cost tree_budget(grid).
  NearestPoints(std::span<const double> xyz, const PointHashGrid& grid);
  // The same over a shared tree, the grid answering until its searches have
  // cost `budget` points read.
  NearestPoints(const PointHashGrid& grid, LazyKdTree& tree, double budget);

  // As PointKdTree::knn_search. Points at equal distance come in index
  // order when the grid answers, in the tree's order otherwise; the k-th
  // place goes, among equals, to the lowest index or to the one the tree
  // meets first.
  std::size_t search(const double* query, std::size_t k, std::uint32_t* indices,
                     double* squared_distances);
  bool built_tree() const { return use_tree_; }

 private:
  const PointHashGrid& grid_;
  std::unique_ptr<LazyKdTree> own_tree_;
  LazyKdTree& tree_;
  double budget_;
  bool use_tree_ = false;
  std::vector<Neighbour> found_;
  double grid_cost_ = 0;  // of the grid's searches so far, in points read
};

}  // namespace sspc::engine
