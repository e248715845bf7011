#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "error/error.hpp"
#include "io/png_image.hpp"

namespace fs = std::filesystem;
using sspc::io::RgbImage;

namespace {

std::string scratch_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sspc-png-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

}  // namespace

TEST_CASE("an RGB image comes back from its PNG pixel for pixel", "[render][png]") {
  RgbImage image(37, 11);
  for (std::uint32_t y = 0; y < image.height; ++y)
    for (std::uint32_t x = 0; x < image.width; ++x) {
      std::uint8_t* p = image.at(x, y);
      p[0] = std::uint8_t(7 * x), p[1] = std::uint8_t(23 * y), p[2] = std::uint8_t(x * y);
    }
  const std::string path = scratch_path("round.png");
  sspc::io::write_png(image, path);
  const RgbImage back = sspc::io::read_png(path);
  CHECK(back.width == 37);
  CHECK(back.height == 11);
  CHECK(back.pixels == image.pixels);
  fs::remove(path);
}

TEST_CASE("a PNG that cannot be written leaves no file", "[render][png]") {
  const std::string path = scratch_path("no-such-dir/out.png");
  CHECK_THROWS_AS(sspc::io::write_png(RgbImage(4, 4), path), sspc::Error);
  CHECK_FALSE(fs::exists(path));
  RgbImage bad(4, 4);
  bad.pixels.pop_back();
  const std::string target = scratch_path("bad.png");
  CHECK_THROWS_AS(sspc::io::write_png(bad, target), sspc::Error);
  CHECK_FALSE(fs::exists(target));
}

TEST_CASE("a file that is no PNG is refused on reading", "[render][png]") {
  const std::string path = scratch_path("not.png");
  { std::FILE* f = std::fopen(path.c_str(), "wb"); std::fputs("not a png at all", f); std::fclose(f); }
  CHECK_THROWS_AS(sspc::io::read_png(path), sspc::Error);
  fs::remove(path);
}

TEST_CASE("a picture of few colours is stored with a palette and reads back the same", "[render][png]") {
  RgbImage image(64, 40, 255);
  for (std::uint32_t y = 0; y < image.height; ++y)
    for (std::uint32_t x = 0; x < image.width; ++x) {
      std::uint8_t* p = image.at(x, y);
      p[0] = std::uint8_t((x / 4) * 16), p[1] = std::uint8_t(y % 3), p[2] = 9;  // 16 x 3 colours
    }
  auto colour_type = [](const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    unsigned char header[26] = {};
    const std::size_t got = std::fread(header, 1, sizeof header, f);
    std::fclose(f);
    return got == sizeof header ? int(header[25]) : -1;  // IHDR's colour type
  };
  const std::string few = scratch_path("few.png");
  sspc::io::write_png(image, few);
  CHECK(colour_type(few) == 3);  // indexed
  CHECK(sspc::io::read_png(few).pixels == image.pixels);
  // 257 colours: RGB.
  RgbImage many(257, 1);
  for (std::uint32_t x = 0; x < many.width; ++x) many.at(x, 0)[0] = std::uint8_t(x), many.at(x, 0)[1] = std::uint8_t(x / 256);
  const std::string rgb = scratch_path("many.png");
  sspc::io::write_png(many, rgb);
  CHECK(colour_type(rgb) == 2);  // truecolour
  CHECK(sspc::io::read_png(rgb).pixels == many.pixels);
  fs::remove(few);
  fs::remove(rgb);
}
