#pragma once
// The fine x-y grid that pass 1 counts points in and builds tiles from.
// z is not split: scans at city scale are mostly 2.5D, so splitting the
// vertical extent would only cut surfaces into thin slabs without bounding
// the tile population any better.
#include <array>
#include <cstddef>

namespace sspc::streaming {

// Cells are half-open [edge(k), edge(k + 1)) on each axis except the last
// one, which is closed so the bbox maximum has a home. Every cell but the
// last of an axis is at least `halo` wide, so the box of a cell grown by the
// halo reaches no further than the neighbouring cells.
class CellGrid {
 public:
  static constexpr std::size_t kMaxCellsPerAxis = 1024;

  // Covers the x-y extent of the box with at most kMaxCellsPerAxis cells per
  // axis. Throws InvalidArgument for a non-finite box, max < min on an axis,
  // or a negative or non-finite halo.
  CellGrid(const std::array<double, 3>& bbox_min, const std::array<double, 3>& bbox_max,
           double halo);

  std::size_t columns() const { return count_[0]; }
  std::size_t rows() const { return count_[1]; }
  std::size_t cell_count() const { return count_[0] * count_[1]; }
  std::size_t index(std::size_t column, std::size_t row) const { return row * count_[0] + column; }
  const std::array<double, 3>& min() const { return min_; }
  const std::array<double, 3>& max() const { return max_; }

  // Edge k in 0..n of axis 0 (x) or 1 (y): the lower edge of cell k, the
  // bbox maximum for k == n.
  double edge(int axis, std::size_t k) const {
    return k == count_[axis] ? max_[axis] : min_[axis] + static_cast<double>(k) * width_[axis];
  }
  // The cell of `axis` holding v; values outside the box clamp to its border.
  // Inline: pass 1 asks it several times for every input point.
  std::size_t cell(int axis, double v) const {
    const std::size_t n = count_[axis];
    const double t = (v - min_[axis]) * inverse_width_[axis];
    std::size_t k = 0;
    if (t > 0) k = t >= static_cast<double>(n) ? n - 1 : static_cast<std::size_t>(t);
    // The product may round across an edge; settle on the cell whose edges,
    // computed exactly as edge() computes them, bracket v.
    while (k > 0 && v < edge(axis, k)) --k;
    while (k + 1 < n && v >= edge(axis, k + 1)) ++k;
    return k;
  }
  std::size_t cell_of(double x, double y) const { return index(cell(0, x), cell(1, y)); }

 private:
  std::array<double, 3> min_;
  std::array<double, 3> max_;
  std::array<double, 2> width_{1, 1};
  // Multiplying by it finds a value's cell to within one; edge() decides.
  std::array<double, 2> inverse_width_{1, 1};
  std::array<std::size_t, 2> count_{1, 1};
};

}  // namespace sspc::streaming
