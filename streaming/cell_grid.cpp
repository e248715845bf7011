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
  for (int a = 0; a < 2; ++a) inverse_width_[a] = 1 / width_[a];
}

}  // namespace sspc::streaming
