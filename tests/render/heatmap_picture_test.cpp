#include <catch2/catch.hpp>

#include <cmath>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <utility>
#include <vector>

#include "error/error.hpp"
#include "io/png_image.hpp"
#include "render/colour_map.hpp"
#include "render/heatmap_picture.hpp"
#include "tools/cloud_comparison.hpp"
#include "tools/heatmap_file.hpp"

namespace fs = std::filesystem;
using namespace sspc::render;

namespace {

Rgb pixel(const sspc::io::RgbImage& image, int x, int y) {
  const std::uint8_t* p = image.at(std::uint32_t(x), std::uint32_t(y));
  return {p[0], p[1], p[2]};
}

// A 100 x 100 grid of unit spacing on z = 0, the test cloud the same grid
// lifted by up to 0.01 from left to right, with kDisplaced points moved far
// up: those reference points are the worst 0.1 % (10 of 10 000).
struct PlaneCase {
  std::vector<double> ref, test;
  std::vector<std::size_t> displaced;
};

PlaneCase plane_case() {
  PlaneCase c;
  for (int j = 0; j < 100; ++j)
    for (int i = 0; i < 100; ++i) {
      c.ref.insert(c.ref.end(), {double(i), double(j), 0.0});
      c.test.insert(c.test.end(), {double(i), double(j), 0.01 * i / 99.0});
    }
  const std::pair<int, int> moved[] = {{10, 10}, {50, 50}, {90, 20}, {20, 80}, {70, 70},
                                       {30, 40}, {60, 15}, {85, 85}, {40, 65}, {15, 55}};
  for (const auto& [i, j] : moved) {
    const std::size_t k = std::size_t(j) * 100 + std::size_t(i);
    c.test[3 * k + 2] = 5;
    c.displaced.push_back(k);
  }
  return c;
}

std::vector<double> nearest_distances(const std::vector<double>& ref, const std::vector<double>& test) {
  std::vector<double> d(ref.size() / 3);
  for (std::size_t a = 0; a < d.size(); ++a) {
    double best = INFINITY;
    // The grid's nearest test point is within one row of the same index.
    for (std::size_t b = (a >= 101 ? a - 101 : 0); b < std::min(test.size() / 3, a + 102); ++b) {
      const double dx = ref[3 * a] - test[3 * b], dy = ref[3 * a + 1] - test[3 * b + 1],
                   dz = ref[3 * a + 2] - test[3 * b + 2];
      best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
    d[a] = best;
  }
  return d;
}

bool inside(int x, int y, int x0, int y0, int w, int h) { return x >= x0 && y >= y0 && x < x0 + w && y < y0 + h; }

}  // namespace

TEST_CASE("heat map of a plane: colours, bar, ticks and the worst points where expected", "[render]") {
  const PlaneCase c = plane_case();
  const std::vector<double> distances = nearest_distances(c.ref, c.test);
  const HeatmapPicture picture = draw_heatmap(c.ref, distances, View::top, 480);
  const HeatmapLayout& l = picture.layout;
  const sspc::io::RgbImage& image = picture.image;
  REQUIRE(image.width == 480);
  REQUIRE(image.height == l.height);
  CHECK(picture.scale_max == Approx(0.01));

  std::set<std::size_t> worst(picture.worst.begin(), picture.worst.end());
  CHECK(worst == std::set<std::size_t>(c.displaced.begin(), c.displaced.end()));

  // Expected marker squares, centred on the displaced points' pixels.
  std::vector<std::pair<int, int>> centres;
  for (const std::size_t k : c.displaced) {
    int x = 0, y = 0;
    double depth = 0;
    REQUIRE(l.frame.pixel_of(&c.ref[3 * k], x, y, depth));
    centres.emplace_back(l.plot_x + x, l.plot_y + y);
  }
  const int half = l.marker_size / 2;
  auto in_marker = [&](int x, int y) {
    for (const auto& [cx, cy] : centres)
      if (inside(x, y, cx - half, cy - half, l.marker_size, l.marker_size)) return true;
    return false;
  };

  std::size_t lowest = kColourMapSize, highest = 0;
  int marker_pixels = 0, expected_marker_pixels = 0, foreign = 0;
  std::set<std::size_t> plot_indices;
  for (int y = l.plot_y; y < l.plot_y + int(l.frame.height()); ++y)
    for (int x = l.plot_x; x < l.plot_x + int(l.frame.width()); ++x) {
      const Rgb p = pixel(image, x, y);
      const bool expected = in_marker(x, y);
      expected_marker_pixels += expected;
      if (p == kWorstMarker) {
        ++marker_pixels;
        CHECK(expected);
        continue;
      }
      CHECK_FALSE(expected);
      const std::size_t index = index_of_colour(p);
      if (index == kColourMapSize) {
        ++foreign;
        continue;
      }
      lowest = std::min(lowest, index), highest = std::max(highest, index);
      plot_indices.insert(index);
    }
  CHECK(marker_pixels == expected_marker_pixels);
  CHECK(marker_pixels == 10 * l.marker_size * l.marker_size);
  CHECK(foreign == 0);  // a face-on plane covers its plot: no background
  CHECK(lowest <= 3);
  CHECK(highest >= kColourMapSize - 4);
  // Left (small distance) to right (large).
  const int mid_y = l.plot_y + int(l.frame.height()) / 2 + 3;
  CHECK(index_of_colour(pixel(image, l.plot_x + 1, mid_y)) < 10);
  CHECK(index_of_colour(pixel(image, l.plot_x + int(l.frame.width()) - 2, mid_y)) > kColourMapSize - 10);

  // The bar runs from the top of the map at its top to the bottom.
  const int bar_x = l.bar_x + l.bar_width / 2;
  std::size_t previous = kColourMapSize;
  std::set<std::size_t> bar_indices;
  for (int y = l.bar_y; y < l.bar_y + l.bar_height; ++y) {
    const std::size_t index = index_of_colour(pixel(image, bar_x, y));
    REQUIRE(index < kColourMapSize);
    CHECK(index <= previous);
    previous = index;
    bar_indices.insert(index);
  }
  CHECK(bar_indices.size() == std::size_t(kHeatmapBands));
  for (const std::size_t index : plot_indices) CHECK(bar_indices.count(index) == 1);
  CHECK(index_of_colour(pixel(image, bar_x, l.bar_y)) == kColourMapSize - 1);
  CHECK(index_of_colour(pixel(image, bar_x, l.bar_y + l.bar_height - 1)) == 0);
  // Tick labels: ink right of the bar at the top and bottom ticks.
  auto ink_near = [&](int row) {
    int ink = 0;
    for (int y = row - 4 * l.scale; y <= row + 4 * l.scale; ++y)
      for (int x = l.bar_x + l.bar_width + 4 * l.scale; x < int(image.width); ++x) ink += pixel(image, x, y) == kText;
    return ink;
  };
  CHECK(ink_near(l.bar_y) > 10);
  CHECK(ink_near(l.bar_y + l.bar_height - 1) > 5);
  // The legend's swatch of the worst points.
  for (int y = l.swatch_y; y < l.swatch_y + l.swatch_size; ++y)
    for (int x = l.swatch_x; x < l.swatch_x + l.swatch_size; ++x) CHECK(pixel(image, x, y) == kWorstMarker);
}

TEST_CASE("heat map through compare's files: the PNG read back is the picture", "[render]") {
  const PlaneCase c = plane_case();
  const fs::path dir = fs::temp_directory_path() / ("sspc-heatmap-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto write_xyz = [&](const std::vector<double>& xyz, const fs::path& path) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    for (std::size_t i = 0; i < xyz.size(); i += 3) std::fprintf(f, "%.17g %.17g %.17g\n", xyz[i], xyz[i + 1], xyz[i + 2]);
    std::fclose(f);
  };
  write_xyz(c.ref, dir / "ref.xyz");
  write_xyz(c.test, dir / "test.xyz");
  sspc::engine::MetricsOptions options;
  options.keep_ref_distances = true;
  const sspc::tools::FileComparison comparison =
      sspc::tools::compare_files((dir / "ref.xyz").string(), (dir / "test.xyz").string(), options);
  REQUIRE(comparison.geometry.ref_distances.size() == 10000);
  const std::vector<double> expected = nearest_distances(c.ref, c.test);
  for (std::size_t i = 0; i < expected.size(); ++i)
    REQUIRE(comparison.geometry.ref_distances[i] == Approx(expected[i]).margin(1e-12));

  const std::string png = (dir / "heat.png").string();
  const double top = sspc::tools::write_heatmap(comparison, View::front, 320, png);
  CHECK(top == Approx(0.01));
  const sspc::io::RgbImage back = sspc::io::read_png(png);
  const HeatmapPicture picture = draw_heatmap(comparison.ref_xyz, comparison.geometry.ref_distances, View::front, 320);
  CHECK(back.width == 320);
  CHECK(back.height == picture.image.height);
  CHECK(back.pixels == picture.image.pixels);
  fs::remove_all(dir);
}

TEST_CASE("heat map arguments are checked", "[render]") {
  const std::vector<double> xyz{0, 0, 0, 1, 1, 1};
  const std::vector<double> one{0.5};
  CHECK_THROWS_AS(draw_heatmap(xyz, one, View::top, 480), sspc::Error);
  const std::vector<double> two{0.5, 0.25};
  CHECK_THROWS_AS(draw_heatmap(xyz, two, View::top, kMinHeatmapWidth - 1), sspc::Error);
  CHECK(draw_heatmap(xyz, two, View::side, kMinHeatmapWidth).image.width == kMinHeatmapWidth);
}
