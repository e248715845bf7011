#include "io/png_image.hpp"

#include <png.h>

#include <cstring>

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
  png.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  // The first call measures, the second encodes into the buffer.
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.pixels.data(), 0, nullptr))
    fail(path, "cannot encode the PNG", png);
  std::vector<std::uint8_t> bytes(size);
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, image.pixels.data(), 0, nullptr))
    fail(path, "cannot encode the PNG", png);
  bytes.resize(size);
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
