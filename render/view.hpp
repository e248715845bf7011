#pragma once
// Orthographic views of a cloud and the frame that maps a view's plane to
// pixels. top looks down -z (x right, y up), front looks along +y (x
// right, z up), side looks along +x (-y right, z up). Depth grows away
// from the viewer.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace sspc::render {

enum class View { top, front, side };

std::optional<View> view_named(std::string_view name);  // "top", "front", "side"
const char* view_name(View view);

struct ViewPoint {
  double u = 0;      // right in the picture
  double v = 0;      // up in the picture
  double depth = 0;  // away from the viewer
};

ViewPoint project(View view, const double* xyz);

struct Box3 {
  std::array<double, 3> min{};
  std::array<double, 3> max{};
};

// Where the view of a box lands in a picture: pixel (0, 0) is the top-left
// corner of the box's projection, every pixel `pixel_size` file units wide.
class PlotFrame {
 public:
  // Fits the projection of `box` in `max_width` x `max_height` pixels,
  // keeping its aspect; a flat projection takes at least one pixel.
  PlotFrame(View view, const Box3& box, std::uint32_t max_width, std::uint32_t max_height);
  PlotFrame() = default;  // one pixel of the unit box's top view

  View view() const { return view_; }
  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }
  double pixel_size() const { return pixel_size_; }
  double depth_min() const { return depth_min_; }
  double depth_range() const { return depth_range_; }
  // The pixel a point falls in; false outside the frame.
  bool pixel_of(const double* xyz, int& x, int& y, double& depth) const;

 private:
  View view_ = View::top;
  double u_min_ = 0, v_max_ = 0, depth_min_ = 0, depth_range_ = 0;
  double pixel_size_ = 1;
  std::uint32_t width_ = 1, height_ = 1;
};

}  // namespace sspc::render
