#pragma once
// An 8-bit RGB picture and its PNG file, through libpng. The file is
// written through io::AtomicFile, so a failed write leaves nothing under
// the target name. A picture of at most 256 colours is stored with a
// palette; it reads back as the same RGB.
#include <cstdint>
#include <string>
#include <vector>

namespace sspc::io {

struct RgbImage {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> pixels;  // 3 * width * height: rows top to bottom, R G B

  RgbImage() = default;
  RgbImage(std::uint32_t w, std::uint32_t h, std::uint8_t fill = 0)
      : width(w), height(h), pixels(std::size_t{3} * w * h, fill) {}
  std::uint8_t* at(std::uint32_t x, std::uint32_t y) { return &pixels[3 * (std::size_t{y} * width + x)]; }
  const std::uint8_t* at(std::uint32_t x, std::uint32_t y) const {
    return &pixels[3 * (std::size_t{y} * width + x)];
  }
};

// Throws InvalidArgument for an empty image or one whose pixels do not
// match its size, Io naming `path` when libpng or the file system refuses.
void write_png(const RgbImage& image, const std::string& path);

// Any PNG libpng reads, converted to 8-bit RGB (alpha composed on black).
// Throws Io naming `path` when it cannot be opened or is not a PNG.
RgbImage read_png(const std::string& path);

}  // namespace sspc::io
