#include "streaming/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "error/error.hpp"

namespace sspc::streaming {

CellGrid::CellGrid(const std::array<double, 3>& bbox_min, const std::array<double, 3>& bbox_max,
                   double halo)
    : min_(bbox_min), max_(bbox_max) {
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(bbox_min[a]) || !std::isfinite(bbox_max[a]) || bbox_max[a] < bbox_min[a])
      throw Error(ErrorCode::InvalidArgument, "cell grid: the box must be finite and ordered on axis " +
                                                  std::to_string(a));
  if (!std::isfinite(halo) || halo < 0)
    throw Error(ErrorCode::InvalidArgument, "cell grid: the halo must be finite and not negative");
  constexpr auto kMax = static_cast<double>(kMaxCellsPerAxis);
  for (int a = 0; a < 2; ++a) {
    const double extent = max_[a] - min_[a];
    if (!(extent > 0)) continue;  // one cell; its width is never used
    width_[a] = std::max(extent / kMax, halo);
    if (!(width_[a] > 0)) {  // an extent so small its share underflows
      width_[a] = 1;
      continue;
    }
    auto n = static_cast<std::size_t>(std::clamp(std::ceil(extent / width_[a]), 1.0, kMax));
    // Rounding may leave the last regular edge at or past the maximum; the
    // last cell must keep a positive width.
    while (n > 1 && min_[a] + static_cast<double>(n - 1) * width_[a] >= max_[a]) --n;
    count_[a] = n;
  }
}

std::size_t CellGrid::cell(int axis, double v) const {
  const std::size_t n = count_[axis];
  const double t = std::floor((v - min_[axis]) / width_[axis]);
  std::size_t k = 0;
  if (t > 0) k = t >= static_cast<double>(n) ? n - 1 : static_cast<std::size_t>(t);
  // The division may round across an edge; settle on the cell whose edges,
  // computed exactly as edge() computes them, bracket v.
  while (k > 0 && v < edge(axis, k)) --k;
  while (k + 1 < n && v >= edge(axis, k + 1)) ++k;
  return k;
}

}  // namespace sspc::streaming
