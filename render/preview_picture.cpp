#include "render/preview_picture.hpp"

#include <cmath>

#include "render/colour_map.hpp"

namespace sspc::render {

namespace {

std::uint8_t shaded(std::uint8_t channel, float shade) {
  return static_cast<std::uint8_t>(std::lround(float(channel) * shade));
}

}  // namespace

io::RgbImage draw_preview(const DepthRaster& raster) {
  const PlotFrame& frame = raster.frame();
  io::RgbImage image(frame.width(), frame.height(), 255);
  for (std::uint32_t y = 0; y < frame.height(); ++y)
    for (std::uint32_t x = 0; x < frame.width(); ++x) {
      if (!raster.covered(x, y)) continue;
      const Rgb c = colour_at(raster.value(x, y));
      const float s = raster.shade(x, y);
      std::uint8_t* p = image.at(x, y);
      p[0] = shaded(c.r, s), p[1] = shaded(c.g, s), p[2] = shaded(c.b, s);
    }
  return image;
}

}  // namespace sspc::render
