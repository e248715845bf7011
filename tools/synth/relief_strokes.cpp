#include "tools/synth/relief_strokes.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>

#include "tools/synth/portable_math.hpp"

namespace sspc::tools {
namespace {

using Polyline = std::initializer_list<std::pair<double, double>>;

void append_polyline(std::vector<Segment2>& out, Polyline points) {
  const auto* previous = points.begin();
  for (const auto* p = previous + 1; p != points.end(); previous = p, ++p)
    out.push_back({previous->first, previous->second, p->first, p->second});
}

std::vector<Segment2> strokes(std::initializer_list<Polyline> polylines) {
  std::vector<Segment2> out;
  for (const Polyline& line : polylines) append_polyline(out, line);
  return out;
}

}  // namespace

double distance_to_segments(double x, double y, const std::vector<Segment2>& segments) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment2& s : segments) {
    const double dx = s.bx - s.ax, dy = s.by - s.ay;
    const double px = x - s.ax, py = y - s.ay;
    const double length2 = dx * dx + dy * dy;
    const double t = length2 > 0 ? std::clamp((px * dx + py * dy) / length2, 0.0, 1.0) : 0.0;
    const double ex = px - t * dx, ey = py - t * dy;
    best = std::min(best, ex * ex + ey * ey);
  }
  return std::sqrt(best);
}

std::vector<Segment2> glyph_strokes(char letter) {
  // clang-format off
  switch (letter) {
    case 'A': return strokes({{{0, 0}, {0.3, 1}, {0.6, 0}}, {{0.1, 0.33}, {0.5, 0.33}}});
    case 'C': return strokes({{{0.6, 0.85}, {0.45, 1}, {0.15, 1}, {0, 0.85}, {0, 0.15},
                               {0.15, 0}, {0.45, 0}, {0.6, 0.15}}});
    case 'E': return strokes({{{0.6, 1}, {0, 1}, {0, 0}, {0.6, 0}}, {{0, 0.5}, {0.45, 0.5}}});
    case 'F': return strokes({{{0.6, 1}, {0, 1}, {0, 0}}, {{0, 0.5}, {0.45, 0.5}}});
    case 'I': return strokes({{{0.3, 0}, {0.3, 1}}, {{0.1, 1}, {0.5, 1}}, {{0.1, 0}, {0.5, 0}}});
    case 'L': return strokes({{{0, 1}, {0, 0}, {0.6, 0}}});
    case 'M': return strokes({{{0, 0}, {0, 1}, {0.3, 0.45}, {0.6, 1}, {0.6, 0}}});
    case 'P': return strokes({{{0, 0}, {0, 1}, {0.45, 1}, {0.6, 0.85}, {0.6, 0.65},
                               {0.45, 0.5}, {0, 0.5}}});
    case 'R': return strokes({{{0, 0}, {0, 1}, {0.45, 1}, {0.6, 0.85}, {0.6, 0.65},
                               {0.45, 0.5}, {0, 0.5}},
                              {{0.3, 0.5}, {0.6, 0}}});
    case 'S': return strokes({{{0.6, 0.85}, {0.45, 1}, {0.15, 1}, {0, 0.85}, {0, 0.65},
                               {0.15, 0.52}, {0.45, 0.48}, {0.6, 0.35}, {0.6, 0.15},
                               {0.45, 0}, {0.15, 0}, {0, 0.15}}});
    case 'T': return strokes({{{0, 1}, {0.6, 1}}, {{0.3, 1}, {0.3, 0}}});
    case 'Y': return strokes({{{0, 1}, {0.3, 0.5}, {0.6, 1}}, {{0.3, 0.5}, {0.3, 0}}});
    default: return {};
  }
  // clang-format on
}

namespace {

constexpr double kGlyphWidth = 0.6;
constexpr double kAdvance = 0.85;       // in cap heights
constexpr double kGrooveDepth = 0.047;  // in cap heights
constexpr double kGrooveHalfWidth = 0.053;

}  // namespace

Inscription::Inscription(std::string_view text, double baseline, double cap_height)
    : x_start_(-0.5 * kAdvance * cap_height * static_cast<double>(text.size())),
      advance_(kAdvance * cap_height),
      y_min_(baseline - 0.1 * cap_height - kGrooveHalfWidth * cap_height),
      y_max_(baseline + 1.1 * cap_height + kGrooveHalfWidth * cap_height) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const double k = static_cast<double>(i);
    // Fixed per-letter variation: repeated letters are similar, not equal.
    const double tilt = 0.05 * portable_sin(2.3 * k + 0.5);
    const double scale = cap_height * (1.0 + 0.05 * portable_sin(1.7 * k + 1.1));
    Letter letter{glyph_strokes(text[i]),      x_start_ + (k + 0.5) * advance_,
                  baseline + 0.5 * cap_height, portable_cos(tilt),
                  portable_sin(tilt),          kGrooveDepth * scale,
                  kGrooveHalfWidth * scale};
    for (Segment2& s : letter.strokes) {
      s = {(s.ax - 0.5 * kGlyphWidth) * scale, (s.ay - 0.5) * scale,
           (s.bx - 0.5 * kGlyphWidth) * scale, (s.by - 0.5) * scale};
    }
    letters_.push_back(std::move(letter));
  }
}

double Inscription::relief(double x, double y) const {
  if (y < y_min_ || y > y_max_) return 0.0;
  const double s = (x - x_start_) / advance_;
  if (s < 0.0 || s >= static_cast<double>(letters_.size())) return 0.0;
  const Letter& letter = letters_[static_cast<std::size_t>(s)];
  if (letter.strokes.empty()) return 0.0;
  const double dx = x - letter.cx, dy = y - letter.cy;
  const double u = letter.cos_tilt * dx + letter.sin_tilt * dy;
  const double v = -letter.sin_tilt * dx + letter.cos_tilt * dy;
  const double d = distance_to_segments(u, v, letter.strokes);
  return d < letter.half_width ? -letter.depth * (1.0 - d / letter.half_width) : 0.0;
}

namespace {

constexpr double kMeanderXStart = -0.084;
constexpr double kMeanderPitch = 0.012;
constexpr int kMeanderCells = 14;
constexpr double kMeanderBase = -0.0635;
constexpr double kMeanderHeight = 0.010;
constexpr double kMeanderDepth = 0.00055;
constexpr double kMeanderHalfWidth = 0.00055;

}  // namespace

MeanderFrieze::MeanderFrieze() {
  // One key hanging from the base line, and the top rule above it; in cell
  // units (x by the pitch, y by the frieze height).
  const std::vector<Segment2> unit =
      strokes({{{0, 0}, {1, 0}},
               {{0.1, 0}, {0.1, 1}, {0.9, 1}, {0.9, 0.3}, {0.35, 0.3}, {0.35, 0.7}, {0.65, 0.7}},
               {{0, 1.3}, {1, 1.3}}});
  for (const Segment2& s : unit) {
    cell_.push_back(
        {s.ax * kMeanderPitch, s.ay * kMeanderHeight, s.bx * kMeanderPitch, s.by * kMeanderHeight});
  }
}

double MeanderFrieze::relief(double x, double y) const {
  if (y < kYMin || y > kYMax) return 0.0;
  const double s = (x - kMeanderXStart) / kMeanderPitch;
  if (s < 0.0 || s >= kMeanderCells) return 0.0;
  const double cell = std::floor(s);
  const double u = (s - cell) * kMeanderPitch;
  const double d = distance_to_segments(u, y - kMeanderBase, cell_);
  if (d >= kMeanderHalfWidth) return 0.0;
  // A rounded chisel; its cut deepens and shallows slightly along the frieze.
  const double depth = kMeanderDepth * (1.0 + 0.08 * portable_sin(0.7 * cell));
  const double r = d / kMeanderHalfWidth;
  return -depth * (1.0 - r * r);
}

}  // namespace sspc::tools
