#include <catch2/catch.hpp>

#include <cmath>

#include "render/bitmap_font.hpp"
#include "render/colour_map.hpp"
#include "render/depth_raster.hpp"
#include "render/preview_picture.hpp"
#include "render/view.hpp"

using namespace sspc::render;

TEST_CASE("views project as documented", "[render]") {
  const double p[3] = {1, 2, 3};
  const ViewPoint top = project(View::top, p), front = project(View::front, p), side = project(View::side, p);
  CHECK((top.u == 1 && top.v == 2 && top.depth == -3));
  CHECK((front.u == 1 && front.v == 3 && front.depth == 2));
  CHECK((side.u == -2 && side.v == 3 && side.depth == 1));
  CHECK(view_named("front") == View::front);
  CHECK_FALSE(view_named("back").has_value());
}

TEST_CASE("the frame keeps the aspect and puts +y at the top of a top view", "[render]") {
  const PlotFrame frame(View::top, Box3{{0, 0, 0}, {200, 100, 5}}, 400, 800);
  CHECK(frame.width() == 400);
  CHECK(frame.height() == 200);
  int x = 0, y = 0;
  double depth = 0;
  const double high_y[3] = {0, 100, 0}, far_corner[3] = {200, 0, 5};
  REQUIRE(frame.pixel_of(high_y, x, y, depth));
  CHECK((x == 0 && y == 0));
  REQUIRE(frame.pixel_of(far_corner, x, y, depth));
  CHECK((x == 399 && y == 199));
  CHECK(depth == 0);  // the highest point is the nearest in a top view
  const double outside[3] = {-1, 0, 0};
  CHECK_FALSE(frame.pixel_of(outside, x, y, depth));
}

TEST_CASE("the z-buffer keeps the nearest point whatever the order", "[render]") {
  const PlotFrame frame(View::top, Box3{{0, 0, 0}, {10, 10, 10}}, 10, 10);
  DepthRaster raster(frame);
  const double low[3] = {5.5, 5.5, 1}, high[3] = {5.5, 5.5, 9}, lower[3] = {5.5, 5.5, 0};
  raster.add_point(low, 0.25f, 1);
  raster.add_point(high, 0.75f, 1);
  raster.add_point(lower, 0.5f, 1);
  CHECK(raster.value(5, 4) == 0.75f);
  CHECK(raster.covered_pixels() == 1);
  raster.add_point(lower, 0.5f, 3);  // a splat covers 3 x 3 pixels, hidden where the high point is
  CHECK(raster.covered_pixels() == 9);
  CHECK(raster.value(5, 4) == 0.75f);
  CHECK(raster.value(6, 5) == 0.5f);
}

TEST_CASE("shading follows the slope of the surface", "[render]") {
  const PlotFrame frame(View::top, Box3{{0, 0, 0}, {20, 10, 20}}, 20, 10);
  DepthRaster raster(frame);
  // Left half flat, right half falling towards +x: it faces away from the
  // light, which comes from -x.
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 10; ++j) {
      const double p[3] = {i + 0.5, j + 0.5, i < 10 ? 20.0 : 2.0 * (20 - i)};
      raster.add_point(p, 0.5f, 1);
    }
  const float flat = raster.shade(4, 5), sloped = raster.shade(15, 5);
  CHECK(flat == Approx(DepthRaster::kAmbient + (1 - DepthRaster::kAmbient) * 0.768).epsilon(1e-4));
  CHECK(sloped < flat - 0.1f);
  CHECK(sloped >= DepthRaster::kAmbient);
}

TEST_CASE("the colour map runs from dark to light, the special colours outside it", "[render]") {
  const auto& table = colour_table();
  auto luminance = [](Rgb c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; };
  // Rounding each channel may wobble a single step; over four it rises.
  for (std::size_t i = 4; i < table.size(); ++i) CHECK(luminance(table[i]) > luminance(table[i - 4]));
  CHECK(colour_at(0) == Rgb{68, 1, 84});
  CHECK(colour_at(1) == Rgb{253, 231, 37});
  CHECK(index_of_colour(kBackground) == kColourMapSize);
  CHECK(index_of_colour(kText) == kColourMapSize);
  CHECK(index_of_colour(kWorstMarker) == kColourMapSize);
}

TEST_CASE("the font draws digits as their glyphs", "[render]") {
  sspc::io::RgbImage image(20, 10, 255);
  draw_text(image, 1, 1, "1", kText, 1);
  int ink = 0;
  for (std::uint32_t y = 0; y < image.height; ++y)
    for (std::uint32_t x = 0; x < image.width; ++x) ink += image.at(x, y)[0] == 0;
  CHECK(ink == 10);  // the '#' of the glyph '1'
  CHECK(image.at(3, 1)[0] == 0);  // its top stroke
  CHECK(text_width("0.5", 2) == (3 * kGlyphAdvance - 1) * 2);
  CHECK_THROWS(draw_text(image, 0, 0, "?", kText, 1));
}

TEST_CASE("the preview colours each pixel by its height and shades it", "[render]") {
  const PlotFrame frame(View::front, Box3{{0, 0, 0}, {16, 16, 16}}, 16, 16);
  DepthRaster raster(frame);
  // A wall facing the viewer, low half and high half, and one empty column.
  for (int i = 0; i < 15; ++i)
    for (int k = 0; k < 16; ++k) {
      const double p[3] = {i + 0.5, 4.0, k + 0.5};
      raster.add_point(p, float(p[2] / 16), 1);
    }
  const sspc::io::RgbImage image = draw_preview(raster);
  REQUIRE((image.width == 16 && image.height == 16));
  for (std::uint32_t y = 0; y < 16; ++y) {
    const std::uint8_t* empty = image.at(15, y);
    CHECK((empty[0] == 255 && empty[1] == 255 && empty[2] == 255));
    for (std::uint32_t x = 0; x < 15; ++x) {
      const Rgb c = colour_at(raster.value(x, y));
      const float s = raster.shade(x, y);
      const std::uint8_t* p = image.at(x, y);
      CHECK(int(p[0]) == int(std::lround(c.r * s)));
      CHECK(int(p[1]) == int(std::lround(c.g * s)));
      CHECK(int(p[2]) == int(std::lround(c.b * s)));
    }
  }
  // Top rows are high: lighter on the colour map than the bottom rows.
  CHECK(raster.value(3, 0) > 0.9f);
  CHECK(raster.value(3, 15) < 0.1f);
}
