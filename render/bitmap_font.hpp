#pragma once
// A 5 x 7 pixel bitmap font for the labels of the pictures: digits, the
// signs of a number ('.', '-', '+', 'e'), '%', the capital letters and a
// space. Each glyph takes a cell 6 pixels wide (one of spacing) and 7 high,
// times `scale`.
#include <cstdint>
#include <string_view>

#include "io/png_image.hpp"
#include "render/colour_map.hpp"

namespace sspc::render {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = kGlyphWidth + 1;

// Whether the font draws `c` (any other character throws Internal).
bool font_has(char c);
int text_width(std::string_view text, int scale);
// Draws `text` with its top-left corner at (x, y), clipped to the image.
// Throws Internal for a character the font does not have.
void draw_text(io::RgbImage& image, int x, int y, std::string_view text, Rgb colour, int scale);

}  // namespace sspc::render
