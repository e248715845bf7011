// The relief scene's geometry: base, motifs, outline, and the stroke
// geometry under them, against values worked out by hand.
#include "tools/synth/relief_scene.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string_view>
#include <vector>

#include "tools/synth/relief_ornaments.hpp"
#include "tools/synth/relief_strokes.hpp"

namespace {

using sspc::tools::distance_to_segments;
using sspc::tools::rosette_relief;
using sspc::tools::RosetteShape;
using sspc::tools::Segment2;

}  // namespace

TEST_CASE("the relief scene has its motifs where they are drawn", "[synth][relief][scene]") {
  const sspc::tools::ReliefScene scene;
  // Base: a shallow cylinder, highest along x = 0.
  CHECK(scene.base(0.0, 0.0) == 0.0);
  CHECK(scene.base(0.09, 0.0) == Approx(std::sqrt(0.16 - 0.0081) - 0.4));
  // Rosette bosses stand out, the ring groove around them is cut.
  CHECK(scene.relief(-0.069, 0.021) == Approx(0.0030));
  CHECK(scene.relief(-0.069 + 1.13 * 0.0105, 0.021) == Approx(-0.0006));
  // Bead crest, and the inscription's grooves are cut below the base.
  CHECK(scene.relief(-0.090 + 0.5 * 0.0095, 0.050) > 0.001);
  double deepest = 0;
  for (double x = -0.06; x < 0.06; x += 0.0001)
    deepest = std::min(deepest, scene.relief(x, -0.0425 + 0.5 * 0.0095));
  CHECK(deepest < -0.0003);
  // Outline: inside, beyond the sides, below the bottom, in the broken corner.
  CHECK(scene.covers(0.0, 0.0));
  CHECK_FALSE(scene.covers(0.099, 0.0));
  CHECK_FALSE(scene.covers(0.0, -0.074));
  CHECK_FALSE(scene.covers(-0.090, 0.052));
  CHECK(scene.covers(0.090, 0.052));
}

TEST_CASE("distance to segments matches the closed form", "[synth][scene]") {
  const std::vector<Segment2> one{{0, 0, 2, 0}};
  CHECK(distance_to_segments(1, 3, one) == 3.0);    // projects inside
  CHECK(distance_to_segments(5, 4, one) == 5.0);    // beyond the end: 3-4-5
  CHECK(distance_to_segments(-3, -4, one) == 5.0);  // before the start
  const std::vector<Segment2> point{{1, 1, 1, 1}};  // degenerate
  CHECK(distance_to_segments(4, 5, point) == 5.0);
  const std::vector<Segment2> two{{0, 0, 2, 0}, {0, 1, 2, 1}};
  CHECK(distance_to_segments(1, 0.75, two) == Approx(0.25));
  CHECK(distance_to_segments(0, 0, {}) == HUGE_VAL);
}

TEST_CASE("the font has every letter of the inscription", "[synth][scene]") {
  for (const char c : std::string_view("SELF SIMILARITY")) {
    INFO(c);
    const std::vector<Segment2> strokes = sspc::tools::glyph_strokes(c);
    CHECK(strokes.empty() == (c == ' '));
    for (const Segment2& s : strokes)
      for (const double v : {s.ax, s.bx}) CHECK((v >= 0.0 && v <= 0.6));
  }
  CHECK(sspc::tools::glyph_strokes('?').empty());
}

TEST_CASE("a rosette repeats under its petal rotation and mirror", "[synth][scene]") {
  for (const bool pointed : {false, true}) {
    const RosetteShape shape{8, 0.01, 0.3, pointed};
    const double turn = 2 * std::numbers::pi / shape.petals;
    double worst = 0, peak = 0;
    for (double r = 0.0005; r < 0.0125; r += 0.0007)
      for (double a = 0; a < 2 * std::numbers::pi; a += 0.05) {
        const double h = rosette_relief(r * std::cos(a), r * std::sin(a), shape);
        const double turned = rosette_relief(r * std::cos(a + turn), r * std::sin(a + turn), shape);
        // Mirror about a petal axis (at the rotation angle).
        const double m = 2 * shape.rotation - a;
        const double mirrored = rosette_relief(r * std::cos(m), r * std::sin(m), shape);
        worst = std::max({worst, std::abs(h - turned), std::abs(h - mirrored)});
        peak = std::max(peak, h);
      }
    CHECK(worst < 1e-9);
    CHECK(rosette_relief(0, 0, shape) == Approx(0.0030));  // the boss
    CHECK(peak <= 0.0030);
  }
}
