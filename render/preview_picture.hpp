#pragma once
// The shaded preview of `render`: the nearest surface of each pixel,
// coloured by its height on the colour map and shaded by the slope of the
// z-buffer's depths.
#include "io/png_image.hpp"
#include "render/depth_raster.hpp"

namespace sspc::render {

// A raster whose values are heights in [0, 1], as the frame's size.
io::RgbImage draw_preview(const DepthRaster& raster);

}  // namespace sspc::render
