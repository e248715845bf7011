#include "tools/raster_point_writer.hpp"

#include <utility>

namespace sspc::tools {

RasterPointWriter::RasterPointWriter(render::DepthRaster& raster, double z_min, double z_range, int splat,
                                     std::string name)
    : raster_(raster), z_min_(z_min), z_range_(z_range > 0 ? z_range : 1), splat_(splat), name_(std::move(name)) {}

void RasterPointWriter::write(const io::PointBlock& block) {
  const std::size_t n = block.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = &block.xyz[3 * i];
    raster_.add_point(p, float((p[2] - z_min_) / z_range_), splat_);
  }
  points_ += n;
}

}  // namespace sspc::tools
