#include "render/view.hpp"

#include <algorithm>
#include <cmath>

namespace sspc::render {

std::optional<View> view_named(std::string_view name) {
  if (name == "top") return View::top;
  if (name == "front") return View::front;
  if (name == "side") return View::side;
  return std::nullopt;
}

const char* view_name(View view) {
  switch (view) {
    case View::top: return "top";
    case View::front: return "front";
    case View::side: return "side";
  }
  return "?";
}

ViewPoint project(View view, const double* p) {
  switch (view) {
    case View::top: return {p[0], p[1], -p[2]};
    case View::front: return {p[0], p[2], p[1]};
    case View::side: return {-p[1], p[2], p[0]};
  }
  return {};
}

PlotFrame::PlotFrame(View view, const Box3& box, std::uint32_t max_width, std::uint32_t max_height)
    : view_(view) {
  // The projection of a box is the box of its corners' projections.
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int corner = 0; corner < 8; ++corner) {
    const double p[3] = {(corner & 1) ? box.max[0] : box.min[0], (corner & 2) ? box.max[1] : box.min[1],
                         (corner & 4) ? box.max[2] : box.min[2]};
    const ViewPoint q = project(view, p);
    const double c[3] = {q.u, q.v, q.depth};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
  }
  const double extent_u = hi[0] - lo[0], extent_v = hi[1] - lo[1];
  const double w = std::max<std::uint32_t>(max_width, 1), h = std::max<std::uint32_t>(max_height, 1);
  pixel_size_ = std::max(extent_u / w, extent_v / h);
  if (!(pixel_size_ > 0)) pixel_size_ = std::max({extent_u, extent_v, 1.0});
  // Sizes round up, within the limits; what overhangs by under a hundredth
  // of a pixel (rounding of the box) falls in the last pixel, not a new one.
  width_ = std::uint32_t(std::clamp(std::ceil(extent_u / pixel_size_ - 0.01), 1.0, w));
  height_ = std::uint32_t(std::clamp(std::ceil(extent_v / pixel_size_ - 0.01), 1.0, h));
  u_min_ = lo[0];
  v_max_ = hi[1];
  depth_min_ = lo[2];
  depth_range_ = hi[2] - lo[2];
}

bool PlotFrame::pixel_of(const double* xyz, int& x, int& y, double& depth) const {
  const ViewPoint q = project(view_, xyz);
  const double fx = std::floor((q.u - u_min_) / pixel_size_);
  const double fy = std::floor((v_max_ - q.v) / pixel_size_);
  if (!(fx >= 0 && fy >= 0 && fx <= double(width_) && fy <= double(height_))) return false;
  // A point on the far edge belongs to the last pixel.
  x = int(std::min(fx, double(width_) - 1));
  y = int(std::min(fy, double(height_) - 1));
  depth = q.depth - depth_min_;
  return true;
}

}  // namespace sspc::render
