#pragma once
// Every input point of a tile once (`--keep-points`): each on the tile's
// direct lattice, decoded at its cell's centre clamped into the region as a
// direct point is (direct_lattice.hpp), with as many copies of a cell as
// input points fell in it. Nothing is resampled, so each decoded point is
// one input point, and its attributes are that point's own.
//
// The payload after the tile header (docs/format.md, "Kept points"):
//   varint N, the points (<= 2^24); when N > 0, varint, the order (0 lattice,
//   1 sequence with z predicted by the nearest, 2 sequence with adaptive z,
//   as cell_sequence.hpp names them; 2 is written), then
//   lattice: varint W, the windows (1..N): the occupied blocks of 2^21 cells
//   a side, in ascending (z, y, x) order of their block; per window, varint
//   C (its distinct cells, >= 1, all windows' together at most N), 3
//   varints (its offset), varint L (its depth, <= 21); varints, the sizes
//   of the cells and repeats streams; the cells stream (each window's cells
//   in turn, lattice point coder, count C, depth L); the repeats stream
//   (empty when the cells number N);
//   sequence: 3 varints, the first cell; varint, the size of the sequence
//   stream; the stream: every later point from the one before, as
//   cell_sequence.hpp codes cells (ZPrediction by the order field).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/tile_header.hpp"

namespace sspc::engine {

// The order the points of a tile decode in: cells in Morton order, or the
// tile's own points in their input order (a scanner's, whose neighbours in
// time carry GPS time, returns and scan lines that a spatial order
// scatters).
enum class KeptOrder : std::uint8_t { Lattice = 0, Sequence = 1 };

struct KeptPoints {
  std::vector<std::uint8_t> streams;  // the payload after the tile header
  // Decoded point i is input point order[i]: in lattice order, cells in
  // ascending Morton order of their window, the points of a cell in input
  // order; in sequence, i itself.
  std::vector<std::uint32_t> order;
  std::size_t cells = 0;
  std::size_t cell_bytes = 0;
  std::size_t repeat_bytes = 0;
};

// xyz: the tile's own points (3 per point), all inside header's region, at
// most kMaxDirectPointsPerTile. The lattice is the parameters' direct step
// from the header's origin.
KeptPoints encode_kept_points(const CodecParameters& params, const TileHeader& header, std::span<const double> xyz,
                              KeptOrder order = KeptOrder::Lattice);

// What the head of a kept-point payload declares (the stream bytes
// themselves need not be there).
struct KeptHead {
  KeptOrder order = KeptOrder::Lattice;
  std::size_t head_bytes = 0;  // of the payload before its streams
  std::size_t points = 0;
  std::size_t cells = 0;
  std::size_t cell_bytes = 0;
  std::size_t repeat_bytes = 0;
};
KeptHead kept_points_head(std::span<const std::uint8_t> streams, const std::string& context);

struct DecodedKeptPoints {
  KeptOrder order = KeptOrder::Lattice;
  std::vector<DirectCell> cells;  // one per point, in decoding order
};

// Throws Corrupted / Truncated / LimitExceeded naming `context`.
DecodedKeptPoints decode_kept_points(std::span<const std::uint8_t> streams, const std::string& context);

}  // namespace sspc::engine
