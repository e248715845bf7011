#pragma once
// Regions a range scan misses: occlusions, dark or shiny spots. Each is a
// lobed ellipse placed from the seed, so which samples fall in a hole is a
// pure function of their position and the seed.
#include <cstdint>
#include <vector>

#include "tools/synth/height_scene.hpp"

namespace sspc::tools {

struct ScanHole {
  double cx = 0, cy = 0;  // centre
  double a = 0, b = 0;    // semi-axes, b <= a
  double ux = 1, uy = 0;  // unit direction of the a axis
  // The outline's radius is scaled by 1 + wobble sin(3 t + phase) at polar
  // angle t; the phase is kept as its cosine and sine.
  double wobble = 0;
  double cos_phase = 1, sin_phase = 0;

  bool contains(double x, double y) const;
  // Radius of a disc around the centre that lies wholly inside the hole.
  double inner_radius() const { return b * (1.0 - wobble); }
};

// `count` holes inside the central part of `extent`, sized from it.
std::vector<ScanHole> make_scan_holes(const PlaneRect& extent, std::uint64_t seed, int count);

}  // namespace sspc::tools
