#include "tools/heatmap_file.hpp"

#include "error/error.hpp"
#include "io/png_image.hpp"
#include "render/heatmap_picture.hpp"

namespace sspc::tools {

double write_heatmap(const FileComparison& comparison, render::View view, std::uint32_t width,
                     const std::string& path) {
  if (comparison.ref_xyz.empty())
    throw Error(ErrorCode::Internal, path + ": the comparison kept no reference distances to draw");
  const render::HeatmapPicture picture =
      render::draw_heatmap(comparison.ref_xyz, comparison.geometry.ref_distances, view, width);
  io::write_png(picture.image, path);
  return picture.scale_max;
}

}  // namespace sspc::tools
