#pragma once
// A z-buffer over a PlotFrame: each pixel keeps the nearest point that
// falls on it (drawn as a square splat) and that point's value, and its
// shade comes from the gradient of the kept depths, so surfaces read as
// surfaces without normals in the file.
#include <cstdint>
#include <vector>

#include "render/view.hpp"

namespace sspc::render {

class DepthRaster {
 public:
  explicit DepthRaster(const PlotFrame& frame);

  const PlotFrame& frame() const { return frame_; }
  // The point covers `splat` x `splat` pixels from its own towards the
  // right and down; nearer points win. Points outside the frame are ignored.
  void add_point(const double* xyz, float value, int splat);
  bool covered(std::uint32_t x, std::uint32_t y) const { return depth_[index(x, y)] < kEmpty; }
  float value(std::uint32_t x, std::uint32_t y) const { return value_[index(x, y)]; }
  // Lambert shade in [kAmbient, 1] of the surface the depths describe, lit
  // from the upper left and in front; 1 for a pixel with no neighbours.
  float shade(std::uint32_t x, std::uint32_t y) const;
  std::uint64_t covered_pixels() const;

  static constexpr float kAmbient = 0.3f;

 private:
  static constexpr float kEmpty = 3.0e38f;
  std::size_t index(std::uint32_t x, std::uint32_t y) const { return std::size_t{y} * frame_.width() + x; }
  // Depth change per pixel along one axis, from the covered neighbours.
  float slope(std::uint32_t x, std::uint32_t y, int dx, int dy) const;

  PlotFrame frame_;
  std::vector<float> depth_;  // from the frame's depth_min, in file units
  std::vector<float> value_;
};

// A splat side that closes the gaps between points `spacing` apart.
int splat_for_spacing(double spacing, double pixel_size);

}  // namespace sspc::render
