#pragma once
// The head of every tile payload: where the tile's seed cells are measured
// from, the region the tile owns and (version 4) the tile's patch radius. A tile decodes to exactly the points
// inside its region, so tiles that share a border never both emit a point
// there, and a tile decodes with nothing but the header, dictionary and its
// own payload.
#include <array>
#include <cstddef>
#include <span>
#include <string>

#include "engine/codec/codec_parameters.hpp"
#include "engine/coding/byte_stream.hpp"

namespace sspc::engine {

// Version 4 tile heads end with the tile's radius scale; those before do
// not (the parameters blob says which: CodecParameters::tile_radius_scales).
enum class TileHeaderLayout { Fixed, WithRadiusScale };

inline constexpr std::size_t kFixedTileHeaderSize = 9 * 8;
// The scale, in half octaves of the container's R, is within these.
inline constexpr int kMinRadiusScale = -6;
inline constexpr int kMaxRadiusScale = 6;

inline TileHeaderLayout tile_header_layout(const CodecParameters& params) {
  return params.tile_radius_scales ? TileHeaderLayout::WithRadiusScale : TileHeaderLayout::Fixed;
}

constexpr std::size_t tile_header_size(TileHeaderLayout layout) {
  return kFixedTileHeaderSize + (layout == TileHeaderLayout::WithRadiusScale ? 1 : 0);
}

struct TileHeader {
  std::array<double, 3> origin{};      // seed position = origin + seed_step * cell
  std::array<double, 3> region_min{};  // owned region, half-open: [min, max)
  std::array<double, 3> region_max{};
  // The tile's patch radius is R * 2^(radius_scale / 2): tiles denser or
  // sparser than the container's R was chosen for get their own.
  int radius_scale = 0;

  bool contains(const double* p) const {
    for (int a = 0; a < 3; ++a)
      if (!(p[a] >= region_min[a] && p[a] < region_max[a])) return false;
    return true;
  }
  bool operator==(const TileHeader&) const = default;
};

// Why a header is unusable (a value not finite, a region inverted, a scale
// out of range); empty when it is valid.
std::string tile_header_problem(const TileHeader& header);

// A Fixed layout cannot carry a scale: InvalidArgument unless it is 0.
void write_tile_header(ByteWriter& w, const TileHeader& header, TileHeaderLayout layout);
// Throws Truncated, or Corrupted naming the reader's context and the field.
TileHeader read_tile_header(ByteReader& r, TileHeaderLayout layout);

// The header at the start of a tile payload: Truncated when the payload is
// shorter than one, Corrupted as read_tile_header.
TileHeader read_tile_header(std::span<const std::uint8_t> payload, TileHeaderLayout layout,
                            const std::string& context);

// The payload after its tile header; Truncated when it is shorter than one.
std::span<const std::uint8_t> tile_streams_part(std::span<const std::uint8_t> payload, TileHeaderLayout layout,
                                                const std::string& context);

}  // namespace sspc::engine
