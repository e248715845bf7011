#pragma once
// The nearest point of a fixed cloud, where it is the only one at its
// distance; nothing where several share it. A caller that must break such
// ties as a k-d tree does (the attribute transfer: the same point, the same
// bytes) asks the tree for those queries alone, and so gets the tree's
// answer for every query: a point strictly nearest is any exact search's.
//
// Columns of square cells over x-y, each column's points sorted by z. A
// query reads its own column, then rings of columns around it until no
// column beyond can hold a point as near (with a margin for rounding), each
// column from the query's height up and down while the height difference
// alone leaves room for one. Past 16 rings (a point far from all others)
// it leaves the query to the caller's tree. Distances are the k-d tree's own
// sums ((dx² + dy²) + dz², engine/geometry/kd_tree.hpp), so "the same
// distance" means the same double.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace sspc::engine {

class NearestPointGrid {
 public:
  // xyz: 3*N finite doubles (N < 2^32), copied.
  explicit NearestPointGrid(std::span<const double> xyz);

  std::size_t size() const { return original_.size(); }
  // The index (into the cloud as given) of the point nearest `query` when
  // no other point lies at the same distance; none otherwise (and for an
  // empty cloud).
  std::optional<std::uint32_t> sole_nearest(const double* query) const;

 private:
  // The best distance so far and how many points hold it.
  struct Best {
    double distance;
    std::uint32_t slot;
    std::uint32_t holders;
  };
  void scan_column(std::size_t column, const double* query, Best& best) const;
  // The squared distance along x (axis 0) or y from coordinate q to the
  // columns of index c on that axis, a lower bound (rounded down a little)
  // for every point in them.
  double axis_gap(int axis, std::size_t c, double q) const;

  double lo_[2] = {0, 0};
  double cell_ = 1;
  double slack_ = 0;  // for rounding in cells and gaps
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> column_start_;  // nx * ny + 1
  // The points by column, then by z.
  std::vector<double> x_, y_, z_;
  std::vector<std::uint32_t> original_;
};

}  // namespace sspc::engine
