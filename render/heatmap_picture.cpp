#include "render/heatmap_picture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "error/error.hpp"
#include "render/bitmap_font.hpp"
#include "render/colour_map.hpp"
#include "render/depth_raster.hpp"

namespace sspc::render {

namespace {

constexpr int kTicks = 5;

void fill_rect(io::RgbImage& image, int x, int y, int w, int h, Rgb colour) {
  const int x0 = std::max(x, 0), y0 = std::max(y, 0);
  const int x1 = std::min(x + w, int(image.width)), y1 = std::min(y + h, int(image.height));
  for (int py = y0; py < y1; ++py)
    for (int px = x0; px < x1; ++px) {
      std::uint8_t* p = image.at(std::uint32_t(px), std::uint32_t(py));
      p[0] = colour.r, p[1] = colour.g, p[2] = colour.b;
    }
}

std::string tick_label(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

// Indices of the n / kWorstDivisor largest distances, largest first.
std::vector<std::size_t> worst_points(std::span<const double> distances) {
  std::vector<std::size_t> order(distances.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const std::size_t count = distances.size() / kWorstDivisor;
  auto worse = [&](std::size_t a, std::size_t b) {
    return distances[a] != distances[b] ? distances[a] > distances[b] : a < b;
  };
  std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(count), order.end(), worse);
  order.resize(count);
  return order;
}

// The largest distance among the unmarked points: the top of the bar.
double scale_top(std::span<const double> distances, const std::vector<std::size_t>& worst) {
  std::vector<bool> marked(distances.size(), false);
  for (const std::size_t i : worst) marked[i] = true;
  double top = 0;
  for (std::size_t i = 0; i < distances.size(); ++i)
    if (!marked[i]) top = std::max(top, distances[i]);
  if (top > 0) return top;
  for (const double d : distances) top = std::max(top, d);
  return top > 0 ? top : 1;
}

void draw_plot(io::RgbImage& image, const HeatmapLayout& layout, std::span<const double> xyz,
               std::span<const double> distances, double top) {
  const PlotFrame& frame = layout.frame;
  const std::size_t n = distances.size();
  // Points spread evenly over the plot would be this far apart; a splat of
  // that size closes the gaps of a surface seen face on.
  const double area = double(frame.width()) * frame.height() * frame.pixel_size() * frame.pixel_size();
  const int splat = std::max(splat_for_spacing(std::sqrt(area / double(n)), frame.pixel_size()) - 1, 1);
  DepthRaster raster(frame);
  for (std::size_t i = 0; i < n; ++i) raster.add_point(&xyz[3 * i], float(distances[i] / top), splat);
  for (std::uint32_t y = 0; y < frame.height(); ++y)
    for (std::uint32_t x = 0; x < frame.width(); ++x) {
      if (!raster.covered(x, y)) continue;
      fill_rect(image, layout.plot_x + int(x), layout.plot_y + int(y), 1, 1, band_colour(raster.value(x, y)));
    }
}

void draw_worst(io::RgbImage& image, const HeatmapLayout& layout, std::span<const double> xyz,
                const std::vector<std::size_t>& worst) {
  const int half = layout.marker_size / 2;
  for (const std::size_t i : worst) {
    int x = 0, y = 0;
    double depth = 0;
    if (!layout.frame.pixel_of(&xyz[3 * i], x, y, depth)) continue;
    fill_rect(image, layout.plot_x + x - half, layout.plot_y + y - half, layout.marker_size,
              layout.marker_size, kWorstMarker);
  }
}

void draw_legend(io::RgbImage& image, const HeatmapLayout& l, double top) {
  const int s = l.scale;
  draw_text(image, l.bar_x, l.bar_y - 12 * s, "D1 DISTANCE", kText, s);
  for (int row = 0; row < l.bar_height; ++row) {
    const double t = 1 - double(row) / double(l.bar_height - 1);
    fill_rect(image, l.bar_x, l.bar_y + row, l.bar_width, 1, band_colour(t));
  }
  for (int k = 0; k < kTicks; ++k) {
    const double t = double(k) / (kTicks - 1);
    const int row = l.bar_y + int(std::lround((1 - t) * (l.bar_height - 1)));
    // The tick sits on the bar's right edge: outside it, it would read as a minus sign.
    fill_rect(image, l.bar_x + l.bar_width - 4 * s, row, 4 * s, s, kText);
    draw_text(image, l.bar_x + l.bar_width + 4 * s, row - (kGlyphHeight * s) / 2, tick_label(t * top), kText, s);
  }
  fill_rect(image, l.swatch_x, l.swatch_y, l.swatch_size, l.swatch_size, kWorstMarker);
  draw_text(image, l.swatch_x + l.swatch_size + 4 * s, l.swatch_y, "WORST 0.1%", kText, s);
}

}  // namespace

Rgb band_colour(double t) {
  const double clamped = t > 0 ? std::min(t, 1.0) : 0.0;
  const int band = std::min(int(clamped * kHeatmapBands), kHeatmapBands - 1);
  return colour_at(double(band) / (kHeatmapBands - 1));
}

Box3 bounding_box(std::span<const double> xyz) {
  Box3 box{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3)
    for (std::size_t a = 0; a < 3; ++a)
      box.min[a] = std::min(box.min[a], xyz[i + a]), box.max[a] = std::max(box.max[a], xyz[i + a]);
  return box;
}

HeatmapLayout heatmap_layout(View view, const Box3& box, std::uint32_t width) {
  if (width < kMinHeatmapWidth || width > kMaxPictureWidth)
    throw Error(ErrorCode::InvalidArgument, "heat map: the width must be " + std::to_string(kMinHeatmapWidth) +
                                                " to " + std::to_string(kMaxPictureWidth) + " pixels, got " +
                                                std::to_string(width));
  const int s = width >= 960 ? 2 : 1;
  const int margin = 8 * s, legend = 100 * s;
  const std::uint32_t plot_room = width - std::uint32_t(legend + 2 * margin);
  HeatmapLayout l;
  l.scale = s;
  l.frame = PlotFrame(view, box, plot_room, 2 * width);
  l.width = width;
  l.height = std::max(l.frame.height() + std::uint32_t(2 * margin), std::uint32_t(200 * s));
  l.plot_x = margin + int(plot_room - l.frame.width()) / 2;
  l.plot_y = int(l.height - l.frame.height()) / 2;
  l.bar_x = int(width) - legend;
  l.bar_y = margin + 12 * s;
  l.bar_width = 14 * s;
  l.swatch_size = 7 * s;
  l.swatch_x = l.bar_x;
  l.swatch_y = int(l.height) - margin - l.swatch_size;
  l.bar_height = l.swatch_y - 12 * s - l.bar_y;
  l.marker_size = 3 * s;
  return l;
}

HeatmapPicture draw_heatmap(std::span<const double> xyz, std::span<const double> distances, View view,
                            std::uint32_t width) {
  if (distances.empty() || xyz.size() != 3 * distances.size())
    throw Error(ErrorCode::InvalidArgument, "heat map: needs one distance for each of a non-empty cloud's points");
  HeatmapPicture picture;
  picture.layout = heatmap_layout(view, bounding_box(xyz), width);
  picture.image = io::RgbImage(picture.layout.width, picture.layout.height, 255);
  picture.worst = worst_points(distances);
  picture.scale_max = scale_top(distances, picture.worst);
  draw_plot(picture.image, picture.layout, xyz, distances, picture.scale_max);
  draw_worst(picture.image, picture.layout, xyz, picture.worst);
  draw_legend(picture.image, picture.layout, picture.scale_max);
  return picture;
}

}  // namespace sspc::render
