#pragma once
// The heat map of `compare --heatmap`: every reference point coloured by
// its D1 distance to the test cloud, a colour bar with its values in file
// units, and the worst 0.1 % of the points marked on top in a colour of
// their own, the legend saying so. Plot colours are the colour map's own,
// unshaded, so a pixel's colour reads back as a distance on the bar.
#include <cstdint>
#include <span>
#include <vector>

#include "io/png_image.hpp"
#include "render/colour_map.hpp"
#include "render/view.hpp"

namespace sspc::render {

inline constexpr std::uint32_t kMinHeatmapWidth = 200;
inline constexpr std::uint32_t kMaxPictureWidth = 8192;
// The worst n / kWorstDivisor points are marked: the points the trimmed
// Hausdorff distance of `compare` leaves out.
inline constexpr std::size_t kWorstDivisor = 1000;

// Distances are shown in this many bands of the colour map, lowest and
// highest colour included: a band reads off the bar at a glance, and the
// picture of a noisy error stays small as a PNG.
inline constexpr int kHeatmapBands = 24;
// The colour of a distance at `t` of the bar's top (clamped to [0, 1]).
Rgb band_colour(double t);

// Where everything is in a heat map of `width` pixels for a cloud in `box`.
struct HeatmapLayout {
  int scale = 1;  // of the font and the legend's pieces
  std::uint32_t width = 0, height = 0;  // of the picture
  int plot_x = 0, plot_y = 0;           // the plot's top-left pixel
  int bar_x = 0, bar_y = 0, bar_width = 0, bar_height = 0;  // the colour bar: top is the largest value
  int swatch_x = 0, swatch_y = 0, swatch_size = 0;          // the worst-points marker in the legend
  int marker_size = 0;                  // side of a worst point's square, centred on its pixel
  PlotFrame frame;
};

// Throws InvalidArgument when `width` is outside [kMinHeatmapWidth, kMaxPictureWidth].
HeatmapLayout heatmap_layout(View view, const Box3& box, std::uint32_t width);

struct HeatmapPicture {
  io::RgbImage image;
  HeatmapLayout layout;
  double scale_max = 0;              // the distance at the top of the bar
  std::vector<std::size_t> worst;    // the marked points, worst first
};

// xyz: 3 * N finite coordinates; distances: N values >= 0. Throws
// InvalidArgument on an empty cloud or mismatched sizes.
HeatmapPicture draw_heatmap(std::span<const double> xyz, std::span<const double> distances, View view,
                            std::uint32_t width);

// The box of 3 * N coordinates.
Box3 bounding_box(std::span<const double> xyz);

}  // namespace sspc::render
