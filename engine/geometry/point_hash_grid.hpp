#pragma once
// Points binned into cubic cells of a fixed size, for "is anything within r"
// and "everything within r" queries with r up to the cell size: a query
// reads 2 x 2 x 2 cells (3 along an axis when it
// sits on a cell border). It replaces a k-d tree where one radius is
// asked of many points (the encoder's surface checks), at a fraction of the
// build and query cost. Reads the points in place, like PointKdTree.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace sspc::engine {

class PointHashGrid {
 public:
  // xyz: 3*N doubles, must outlive the grid. Queries may ask up to
  // max_radius (> 0); the cells are at least that wide.
  PointHashGrid(std::span<const double> xyz, double max_radius);

  std::size_t size() const { return xyz_.size() / 3; }

  // Whether any point lies within `radius` (inclusive) of `query`.
  bool any_within(const double* query, double radius) const;
  // Calls visit(index) for every point within `radius` (inclusive), in no
  // particular order.
  template <class Visit>
  void for_each_within(const double* query, double radius, Visit&& visit) const;

 private:
  struct Slot {
    std::uint64_t key = kEmpty;
    std::uint32_t begin = 0, end = 0;  // into order_
  };
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

  bool cell_range(const double* query, double radius, std::int64_t lo[3], std::int64_t hi[3]) const;
  std::uint64_t key_of(const std::int64_t cell[3]) const;
  const Slot* find(std::uint64_t key) const;
  // The slot of key, or the empty one where it goes (the table must have room).
  Slot* probe(std::uint64_t key);
  // The slot of key, claimed if new; grows the table past half full.
  Slot& insert(std::uint64_t key, std::size_t& distinct);
  double squared_distance(std::uint32_t i, const double* q) const {
    const double* p = &xyz_[3 * static_cast<std::size_t>(i)];
    const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
    return dx * dx + dy * dy + dz * dz;  // the order PointKdTree sums in
  }

  std::span<const double> xyz_;
  double cell_ = 1;
  double min_[3] = {0, 0, 0};
  std::int64_t cells_[3] = {0, 0, 0};  // per axis
  std::vector<std::uint32_t> order_;   // point indices grouped by cell
  std::vector<Slot> slots_;            // open addressing, power-of-two size
};

template <class Visit>
void PointHashGrid::for_each_within(const double* query, double radius, Visit&& visit) const {
  std::int64_t lo[3], hi[3];
  if (!cell_range(query, radius, lo, hi)) return;
  const double r_sq = radius * radius;
  std::int64_t c[3];
  for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
    for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
      for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0]) {
        const Slot* s = find(key_of(c));
        if (!s) continue;
        for (std::uint32_t k = s->begin; k < s->end; ++k)
          if (squared_distance(order_[k], query) <= r_sq) visit(order_[k]);
      }
}

}  // namespace sspc::engine
