#pragma once
// A PointWriter that draws the decoded points into a z-buffer instead of a
// file, so `render` never holds the cloud: each point's value is its
// height within the file's box.
#include <string>

#include "io/point_writer.hpp"
#include "render/depth_raster.hpp"

namespace sspc::tools {

class RasterPointWriter final : public io::PointWriter {
 public:
  // Not owned: `raster` outlives the writer. z_min and z_range map heights
  // to [0, 1]; `splat` is each point's side in pixels.
  RasterPointWriter(render::DepthRaster& raster, double z_min, double z_range, int splat, std::string name);
  void write(const io::PointBlock& block) override;
  void commit() override {}
  std::uint64_t points_written() const override { return points_; }
  const std::string& path() const override { return name_; }

 private:
  render::DepthRaster& raster_;
  double z_min_, z_range_;
  int splat_;
  std::string name_;
  std::uint64_t points_ = 0;
};

}  // namespace sspc::tools
