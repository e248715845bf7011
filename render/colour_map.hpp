#pragma once
// The colour map of every picture: a perceptually ordered ramp from dark
// violet through blue and green to yellow (the viridis anchors, joined by
// straight lines in sRGB), as a 256-entry table, plus the few colours that
// are not values: background, text, the marker of the worst points.
#include <array>
#include <cstddef>
#include <cstdint>

namespace sspc::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

inline constexpr std::size_t kColourMapSize = 256;

const std::array<Rgb, kColourMapSize>& colour_table();
// t clamped to [0, 1]; NaN takes the lowest colour.
std::size_t colour_index(double t);
Rgb colour_at(double t);
// The entry of `c`, or kColourMapSize when it is no entry.
std::size_t index_of_colour(Rgb c);

// None of these is in the table, so a pixel says which it is.
inline constexpr Rgb kBackground{255, 255, 255};
inline constexpr Rgb kText{0, 0, 0};
inline constexpr Rgb kWorstMarker{230, 0, 40};

}  // namespace sspc::render
