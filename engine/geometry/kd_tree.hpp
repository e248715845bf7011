#pragma once
// k-d tree over interleaved xyz doubles, read in place through a nanoflann
// adaptor (no copy of the points). Not thread-safe to build; queries are const
// and may run concurrently.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <nanoflann.hpp>

namespace sspc::engine {

class PointKdTree {
 public:
  // xyz: 3*N doubles, must outlive the tree.
  explicit PointKdTree(std::span<const double> xyz);

  std::size_t size() const { return xyz_.size() / 3; }
  std::span<const double> points() const { return xyz_; }

  // All points within `radius` of `query` (inclusive), unsorted, as
  // (index, squared distance) pairs; replaces the contents of `out`.
  void radius_search(const double* query, double radius,
                     std::vector<std::pair<std::uint32_t, double>>& out) const;
  // Number of points within `radius` of `query`.
  std::size_t count_within(const double* query, double radius) const;
  // Whether any point lies within `radius` of `query` (inclusive); stops at
  // the first one.
  bool any_within(const double* query, double radius) const;
  // The nearest point within `radius` (inclusive), of equally near ones the
  // one of smallest index, as (index, squared distance): the answer of every
  // exact search that breaks ties by index (PointHashGrid::nearest_within
  // with k = 1), at a cost that follows the distance to it, not the radius.
  std::optional<std::pair<std::uint32_t, double>> nearest_within(const double* query, double radius) const;
  // The k nearest points, sorted by distance; returns how many were found.
  std::size_t knn_search(const double* query, std::size_t k,
                         std::uint32_t* indices, double* squared_distances) const;

  // nanoflann dataset interface
  std::size_t kdtree_get_point_count() const { return size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return xyz_[3 * i + dim];
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }

 private:
  using Index = nanoflann::KDTreeSingleIndexAdaptor<
      nanoflann::L2_Simple_Adaptor<double, PointKdTree>, PointKdTree, 3,
      std::uint32_t>;
  std::span<const double> xyz_;
  std::unique_ptr<Index> index_;
};

}  // namespace sspc::engine
