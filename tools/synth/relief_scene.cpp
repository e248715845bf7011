#include "tools/synth/relief_scene.hpp"

#include <cmath>

#include "tools/synth/portable_math.hpp"

namespace sspc::tools {
namespace {

// Base surface: z = sqrt(R^2 - x^2) - R + y^2 / (2 Ry), a saddle that is
// mostly a shallow cylinder (about 12 mm of sag over the panel's width).
constexpr double kCylinderRadius = 0.40;
constexpr double kRiseRadius = 1.6;

// Outline of the tablet, metres.
constexpr double kHalfWidth = 0.096;
constexpr double kBottom = -0.071;
constexpr double kArchFoot = 0.056, kArchRise = 0.015, kArchSpan = 0.1;
constexpr double kCornerRadius = 0.009;
// The broken corner: everything beyond the line from (kBreakAx, kBreakAy)
// to (kBreakBx, kBreakBy), give or take a jagged edge, has broken off.
constexpr double kBreakAx = -0.096, kBreakAy = 0.040;
constexpr double kBreakBx = -0.070, kBreakBy = 0.066;

constexpr double kBaselineOfText = -0.0425, kCapHeight = 0.0095;

// Reach of the wavy edges in covers() (sums of their waves' amplitudes).
constexpr double kSideWave = 0.0011, kBottomWave = 0.0008, kTopWave = 0.0004;
constexpr double kBreakJag = 0.0013;

bool inside_rounded_corner(double ax, double y, double half_width) {
  const double cx = half_width - kCornerRadius, cy = kBottom + kCornerRadius;
  if (ax <= cx || y >= cy) return true;
  const double dx = ax - cx, dy = y - cy;
  return dx * dx + dy * dy <= kCornerRadius * kCornerRadius;
}

// Signed distance from the break line, > 0 towards the lost corner.
double across_break(double x, double y) {
  const double ex = kBreakBx - kBreakAx, ey = kBreakBy - kBreakAy;
  return (ex * (y - kBreakAy) - ey * (x - kBreakAx)) / std::sqrt(ex * ex + ey * ey);
}

double along_break(double x, double y) {
  const double ex = kBreakBx - kBreakAx, ey = kBreakBy - kBreakAy;
  return (ex * (x - kBreakAx) + ey * (y - kBreakAy)) / std::sqrt(ex * ex + ey * ey);
}

double arch_top(double x) {
  const double t = x / kArchSpan;
  return kArchFoot + kArchRise * (1.0 - t * t);
}

// Inside the outline whatever its waves: most samples are decided here.
bool surely_inside(double x, double y) {
  return std::abs(x) < kHalfWidth - kCornerRadius - kSideWave && y > kBottom + kBottomWave &&
         y < arch_top(x) - kTopWave && across_break(x, y) < -kBreakJag;
}

}  // namespace

ReliefScene::ReliefScene() : inscription_("SELF SIMILARITY", kBaselineOfText, kCapHeight) {}

PlaneRect ReliefScene::extent() const {
  return {-0.1, 0.1, -0.075, 0.075};
}

bool ReliefScene::covers(double x, double y) const {
  if (surely_inside(x, y)) return true;
  // Wavy edges: a real block's sides are never straight lines.
  const double half_width =
      kHalfWidth + 0.0008 * portable_sin(157.0 * y + 0.4) + 0.0003 * portable_sin(611.0 * y + 1.3);
  const double ax = std::abs(x);
  if (ax > half_width) return false;
  const double bottom =
      kBottom + 0.0006 * portable_sin(131.0 * x + 0.7) + 0.0002 * portable_sin(523.0 * x);
  if (y < bottom) return false;
  if (y > arch_top(x) + kTopWave * portable_sin(97.0 * x + 0.2)) return false;
  if (!inside_rounded_corner(ax, y, half_width)) return false;
  const double along = along_break(x, y);
  const double jag =
      0.0008 * portable_sin(900.0 * along) + 0.0005 * portable_sin(2300.0 * along + 1.0);
  return across_break(x, y) <= jag;
}

double ReliefScene::base(double x, double y) const {
  return std::sqrt(kCylinderRadius * kCylinderRadius - x * x) - kCylinderRadius +
         y * y / (2.0 * kRiseRadius);
}

double ReliefScene::relief(double x, double y) const {
  // The motifs occupy disjoint bands and each is 0 outside its own.
  return beads_.relief(x, y) + rope_.relief(x, y) + rosettes_.relief(x, y) +
         inscription_.relief(x, y) + meander_.relief(x, y);
}

HeightRange ReliefScene::outlier_band() const {
  // Between the base at the panel's sides and just under the rosette
  // bosses, so strictly inside the carved surface's z range.
  return {base(0.09, 0.0), 0.001};
}

}  // namespace sspc::tools
