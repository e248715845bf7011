#include "io/png_image.hpp"

#include <png.h>

#include <cstring>
#include <optional>
#include <unordered_map>

#include "error/error.hpp"
#include "io/atomic_file.hpp"

namespace sspc::io {

namespace {

// libpng's simplified API reports failures through the image structure
// rather than longjmp, so no C++ frame is ever jumped over.
png_image blank_image() {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  return image;
}

// A picture of at most 256 colours (a heat map: its bands, the marker, text
// and background) as palette indices: a third of the bytes to deflate.
struct PaletteImage {
  std::vector<std::uint8_t> indices;  // one a pixel
  std::vector<std::uint8_t> palette;  // R G B an entry
};

std::optional<PaletteImage> as_palette(const RgbImage& image) {
  PaletteImage out;
  out.indices.resize(image.pixels.size() / 3);
  std::unordered_map<std::uint32_t, std::uint8_t> entry_of;
  for (std::size_t i = 0; i < out.indices.size(); ++i) {
    const std::uint8_t* p = &image.pixels[3 * i];
    const std::uint32_t key = std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2];
    auto [at, added] = entry_of.try_emplace(key, std::uint8_t(entry_of.size()));
    if (added) {
      if (entry_of.size() > 256) return std::nullopt;
      out.palette.insert(out.palette.end(), p, p + 3);
    }
    out.indices[i] = at->second;
  }
  return out;
}

// Encodes with the simplified API: the first call measures, the second
// fills the buffer.
bool encode(png_image& png, const void* pixels, const void* palette, std::vector<std::uint8_t>& bytes) {
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, pixels, 0, palette)) return false;
  bytes.resize(size);
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, pixels, 0, palette)) return false;
  bytes.resize(size);
  return true;
}

[[noreturn]] void fail(const std::string& path, const std::string& what, const png_image& image) {
  throw Error(ErrorCode::Io, path + ": " + what + ": " + image.message);
}

}  // namespace

void write_png(const RgbImage& image, const std::string& path) {
  if (image.width == 0 || image.height == 0 ||
      image.pixels.size() != std::size_t{3} * image.width * image.height)
    throw Error(ErrorCode::InvalidArgument, path + ": cannot write an empty or malformed image as PNG");
  png_image png = blank_image();
  png.width = image.width;
  png.height = image.height;
  std::vector<std::uint8_t> bytes;
  bool encoded = false;
  if (const std::optional<PaletteImage> palette = as_palette(image)) {
    png.format = PNG_FORMAT_RGB_COLORMAP;
    png.colormap_entries = png_uint_32(palette->palette.size() / 3);
    encoded = encode(png, palette->indices.data(), palette->palette.data(), bytes);
  } else {
    png.format = PNG_FORMAT_RGB;
    encoded = encode(png, image.pixels.data(), nullptr, bytes);
  }
  if (!encoded) fail(path, "cannot encode the PNG", png);
  AtomicFile file(path);
  file.write(bytes);
  file.commit();
}

RgbImage read_png(const std::string& path) {
  png_image png = blank_image();
  if (!png_image_begin_read_from_file(&png, path.c_str())) fail(path, "cannot read as PNG", png);
  png.format = PNG_FORMAT_RGB;
  RgbImage image(png.width, png.height);
  if (!png_image_finish_read(&png, nullptr, image.pixels.data(), 0, nullptr)) {
    png_image_free(&png);
    fail(path, "cannot decode the PNG", png);
  }
  return image;
}

}  // namespace sspc::io
