// The tile head: both layouts round-trip, and a bad scale or a short head
// is refused with its own error.
#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "engine/codec/tile_header.hpp"
#include "engine/coding/byte_stream.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::TileHeader;
using sspc::engine::TileHeaderLayout;

const TileHeader kHeader{{1.5, -2, 0.25}, {0, 0, -1}, {4, 2, 3}, 0};

std::vector<std::uint8_t> written(const TileHeader& h, TileHeaderLayout layout) {
  sspc::engine::ByteWriter w;
  sspc::engine::write_tile_header(w, h, layout);
  return w.take();
}

TileHeader read_back(const std::vector<std::uint8_t>& bytes, TileHeaderLayout layout) {
  sspc::engine::ByteReader r(bytes, "tile 3");
  return sspc::engine::read_tile_header(r, layout);
}

}  // namespace

TEST_CASE("tile heads of both layouts round-trip; version 4 adds one byte", "[codec][tile_header]") {
  CHECK(written(kHeader, TileHeaderLayout::Fixed).size() == 72);
  CHECK(read_back(written(kHeader, TileHeaderLayout::Fixed), TileHeaderLayout::Fixed) == kHeader);
  for (int scale : {-6, -1, 0, 3, 6}) {
    TileHeader h = kHeader;
    h.radius_scale = scale;
    const auto bytes = written(h, TileHeaderLayout::WithRadiusScale);
    REQUIRE(bytes.size() == sspc::engine::tile_header_size(TileHeaderLayout::WithRadiusScale));
    CHECK(bytes.back() == static_cast<std::uint8_t>(static_cast<std::int8_t>(scale)));
    CHECK(read_back(bytes, TileHeaderLayout::WithRadiusScale) == h);
  }
}

TEST_CASE("tile heads refuse scales out of range and layouts that cannot hold them", "[codec][tile_header]") {
  TileHeader h = kHeader;
  h.radius_scale = 1;
  CHECK(sspc::test::code_of([&] { written(h, TileHeaderLayout::Fixed); }) == ErrorCode::InvalidArgument);
  h.radius_scale = 7;
  CHECK(sspc::test::code_of([&] { written(h, TileHeaderLayout::WithRadiusScale); }) ==
        ErrorCode::InvalidArgument);
  auto bytes = written(kHeader, TileHeaderLayout::WithRadiusScale);
  for (std::uint8_t bad : {std::uint8_t{7}, std::uint8_t{0xF9}, std::uint8_t{0x80}, std::uint8_t{0x7F}}) {
    bytes.back() = bad;
    CHECK(sspc::test::code_of([&] { read_back(bytes, TileHeaderLayout::WithRadiusScale); }) ==
          ErrorCode::Corrupted);
  }
  bytes.pop_back();
  CHECK(sspc::test::code_of([&] { read_back(bytes, TileHeaderLayout::WithRadiusScale); }) ==
        ErrorCode::Truncated);
  CHECK(sspc::test::code_of([&] {
          sspc::engine::tile_streams_part(bytes, TileHeaderLayout::WithRadiusScale, "tile 3");
        }) == ErrorCode::Truncated);
  CHECK(sspc::engine::tile_streams_part(bytes, TileHeaderLayout::Fixed, "tile 3").empty());
}
