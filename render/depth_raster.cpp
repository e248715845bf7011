#include "render/depth_raster.hpp"

#include <algorithm>
#include <cmath>

namespace sspc::render {

DepthRaster::DepthRaster(const PlotFrame& frame)
    : frame_(frame),
      depth_(std::size_t{frame.width()} * frame.height(), kEmpty),
      value_(depth_.size(), 0.0f) {}

void DepthRaster::add_point(const double* xyz, float value, int splat) {
  int x0 = 0, y0 = 0;
  double depth = 0;
  if (!frame_.pixel_of(xyz, x0, y0, depth)) return;
  const float d = float(depth);
  const int x1 = std::min(x0 + splat, int(frame_.width())), y1 = std::min(y0 + splat, int(frame_.height()));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::size_t i = index(std::uint32_t(x), std::uint32_t(y));
      if (d < depth_[i]) depth_[i] = d, value_[i] = value;
    }
}

float DepthRaster::slope(std::uint32_t x, std::uint32_t y, int dx, int dy) const {
  const float here = depth_[index(x, y)];
  auto depth_at = [&](int step, float& out) {
    const long nx = long(x) + step * dx, ny = long(y) + step * dy;
    if (nx < 0 || ny < 0 || nx >= long(frame_.width()) || ny >= long(frame_.height())) return false;
    out = depth_[index(std::uint32_t(nx), std::uint32_t(ny))];
    return out < kEmpty;
  };
  float before = 0, after = 0;
  const bool has_before = depth_at(-1, before), has_after = depth_at(1, after);
  if (has_before && has_after) return (after - before) / 2;
  if (has_after) return after - here;
  if (has_before) return here - before;
  return 0;
}

float DepthRaster::shade(std::uint32_t x, std::uint32_t y) const {
  // Depth slopes in file units per pixel, made unitless by the pixel size:
  // the surface normal is (gx, -gy, -1) up to scale, towards the viewer.
  const double s = frame_.pixel_size();
  const double gx = slope(x, y, 1, 0) / s, gy = -slope(x, y, 0, 1) / s;
  const double nx = gx, ny = gy, nz = 1;
  const double length = std::sqrt(nx * nx + ny * ny + nz * nz);
  // Light from the upper left, in front of the picture.
  constexpr double lx = -0.4, ly = 0.5, lz = 0.768;
  const double lambert = std::max(0.0, (nx * lx + ny * ly + nz * lz) / length);
  return float(kAmbient + (1 - kAmbient) * lambert);
}

std::uint64_t DepthRaster::covered_pixels() const {
  return std::uint64_t(std::count_if(depth_.begin(), depth_.end(), [](float d) { return d < kEmpty; }));
}

int splat_for_spacing(double spacing, double pixel_size) {
  if (!(spacing > 0) || !(pixel_size > 0)) return 1;
  return int(std::clamp(std::ceil(spacing / pixel_size) + 1, 1.0, 16.0));
}

}  // namespace sspc::render
