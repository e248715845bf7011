#pragma once
// The head of every tile payload: where the tile's seed cells are measured
// from and the region the tile owns. A tile decodes to exactly the points
// inside its region, so tiles that share a border never both emit a point
// there, and a tile decodes with nothing but the header, dictionary and its
// own payload.
#include <array>
#include <cstddef>
#include <span>
#include <string>

#include "engine/coding/byte_stream.hpp"

namespace sspc::engine {

inline constexpr std::size_t kTileHeaderSize = 9 * 8;

struct TileHeader {
  std::array<double, 3> origin{};      // seed position = origin + seed_step * cell
  std::array<double, 3> region_min{};  // owned region, half-open: [min, max)
  std::array<double, 3> region_max{};

  bool contains(const double* p) const {
    for (int a = 0; a < 3; ++a)
      if (!(p[a] >= region_min[a] && p[a] < region_max[a])) return false;
    return true;
  }
  bool operator==(const TileHeader&) const = default;
};

// Why a header is unusable (a value not finite, a region inverted); empty
// when it is valid.
std::string tile_header_problem(const TileHeader& header);

void write_tile_header(ByteWriter& w, const TileHeader& header);
// Throws Truncated, or Corrupted naming the reader's context and the field.
TileHeader read_tile_header(ByteReader& r);

// The payload after its tile header; Truncated when it is shorter than one.
std::span<const std::uint8_t> tile_streams_part(std::span<const std::uint8_t> payload,
                                                const std::string& context);

}  // namespace sspc::engine
