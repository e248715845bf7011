#include "render/colour_map.hpp"

#include <cmath>

namespace sspc::render {

namespace {

// viridis at t = 0, 1/8, ..., 1, as published with matplotlib's colour maps.
constexpr std::array<Rgb, 9> kAnchors{{
    {68, 1, 84}, {72, 40, 120}, {62, 73, 137}, {49, 104, 142}, {38, 130, 142},
    {31, 158, 137}, {53, 183, 121}, {110, 206, 88}, {253, 231, 37},
}};

std::uint8_t mix(std::uint8_t a, std::uint8_t b, double f) {
  return static_cast<std::uint8_t>(std::lround(a + (double(b) - a) * f));
}

std::array<Rgb, kColourMapSize> build_table() {
  std::array<Rgb, kColourMapSize> table{};
  const double spans = double(kAnchors.size() - 1);
  for (std::size_t i = 0; i < kColourMapSize; ++i) {
    const double at = double(i) / double(kColourMapSize - 1) * spans;
    const std::size_t lo = std::min(static_cast<std::size_t>(at), kAnchors.size() - 2);
    const double f = at - double(lo);
    const Rgb a = kAnchors[lo], b = kAnchors[lo + 1];
    table[i] = {mix(a.r, b.r, f), mix(a.g, b.g, f), mix(a.b, b.b, f)};
  }
  return table;
}

}  // namespace

const std::array<Rgb, kColourMapSize>& colour_table() {
  static const std::array<Rgb, kColourMapSize> table = build_table();
  return table;
}

std::size_t colour_index(double t) {
  if (!(t > 0)) return 0;
  if (t >= 1) return kColourMapSize - 1;
  return static_cast<std::size_t>(std::lround(t * double(kColourMapSize - 1)));
}

Rgb colour_at(double t) { return colour_table()[colour_index(t)]; }

std::size_t index_of_colour(Rgb c) {
  const auto& table = colour_table();
  for (std::size_t i = 0; i < table.size(); ++i)
    if (table[i] == c) return i;
  return kColourMapSize;
}

}  // namespace sspc::render
