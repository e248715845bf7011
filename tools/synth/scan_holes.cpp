#include "tools/synth/scan_holes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tools/synth/portable_math.hpp"
#include "tools/synth/sample_random.hpp"

namespace sspc::tools {
namespace {

constexpr std::uint64_t kHoleSalt = 0x686F6C6573ull;  // "holes"
constexpr double kMinSize = 0.03, kMaxSize = 0.06;    // semi-axis a, share of min(W, H)
constexpr double kMargin = 0.2;                       // centres avoid this share of each edge

}  // namespace

bool ScanHole::contains(double x, double y) const {
  const double dx = x - cx, dy = y - cy;
  const double reach = a * (1.0 + wobble);
  if (dx * dx + dy * dy >= reach * reach) return false;  // the common case, cheaply
  const double u = (ux * dx + uy * dy) / a;
  const double v = (-uy * dx + ux * dy) / b;
  const double q = std::sqrt(u * u + v * v);
  if (q >= 1.0 + wobble) return false;
  if (q < 1.0 - wobble) return true;
  // sin(3 t + phase) from cos t = u / q and sin t = v / q by the triple-angle
  // formulas, which needs no libm call.
  const double c = u / q, s = v / q;
  const double sin3 = s * (3.0 - 4.0 * s * s), cos3 = c * (4.0 * c * c - 3.0);
  return q < 1.0 + wobble * (sin3 * cos_phase + cos3 * sin_phase);
}

std::vector<ScanHole> make_scan_holes(const PlaneRect& extent, std::uint64_t seed, int count) {
  SplitMix64 rng(stream_key(seed, kHoleSalt));
  const double size = std::min(extent.width(), extent.height());
  std::vector<ScanHole> holes;
  for (int i = 0; i < count; ++i) {
    ScanHole hole;
    hole.cx = extent.x_min + extent.width() * rng.uniform(kMargin, 1.0 - kMargin);
    hole.cy = extent.y_min + extent.height() * rng.uniform(kMargin, 1.0 - kMargin);
    hole.a = size * rng.uniform(kMinSize, kMaxSize);
    hole.b = hole.a * rng.uniform(0.45, 1.0);
    const double angle = rng.uniform(0.0, std::numbers::pi);
    hole.ux = portable_cos(angle);
    hole.uy = portable_sin(angle);
    hole.wobble = rng.uniform(0.05, 0.2);
    const double phase = rng.uniform(0.0, 2.0 * std::numbers::pi);
    hole.cos_phase = portable_cos(phase);
    hole.sin_phase = portable_sin(phase);
    holes.push_back(hole);
  }
  return holes;
}

}  // namespace sspc::tools
