#pragma once
// Where the patches miss, a tile codes input points directly: each on a
// cubic lattice of step s measured from the tile's origin, decoded at its
// cell's centre and clamped into the tile's region. A point then moves by at
// most s·√3/2 (clamping only brings it nearer, since every point a tile owns
// lies in its region), which is how `--max-error` becomes a guarantee.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/codec/tile_header.hpp"
#include "engine/coding/range_coder.hpp"

namespace sspc::engine {

// A cell of the tile's lattice, counted from the tile's origin.
using DirectCell = std::array<std::uint64_t, 3>;
// Widest window a tile may code: cells per axis <= 2^21.
constexpr int kMaxDirectDepth = 21;
// Largest cell coordinate: every cell centre is exact in a double.
constexpr std::uint64_t kMaxDirectCell = std::uint64_t{1} << 52;
// Bounds what a hostile payload can make the decoder allocate.
constexpr std::uint64_t kMaxDirectPointsPerTile = std::uint64_t{1} << 24;

// The step that keeps every directly coded point within `max_error`: the
// cell's half diagonal, shortened by a hair so rounding never crosses it.
double direct_step_for(double max_error);

// Writing decoded coordinates as floats moves a point by up to this share of
// the codec's accuracy: the decompressor writes doubles beyond it
// (streaming/decompressor.cpp).
inline constexpr double kFloatOutputShare = 0.01;
// What a promised bound keeps free of the direct error for that rounding:
// twice the share, since a point nudged back into its region moves by up
// to a whole float step.
inline constexpr double kOutputSlack = 2 * kFloatOutputShare;

class DirectLattice {
 public:
  DirectLattice(const TileHeader& header, double step);

  double step() const { return step_; }

  DirectCell cell_of(const double* p) const;
  // The decoded point of a cell: its centre, clamped into the region.
  void position(const DirectCell& cell, double* out) const;

 private:
  TileHeader header_;
  double step_;
};

// The nearest point to p in the tile's half-open region: a decoded point
// is kept in its tile, and a point of the region only comes nearer.
void clamp_to_region(const TileHeader& header, const double* p, double* out);

// The box of cells a tile codes: cells are offset + [0, 2^depth) per axis.
struct DirectWindow {
  DirectCell offset{};
  int depth = 0;
};

// The smallest window holding every cell (depth may exceed kMaxDirectDepth:
// callers check).
DirectWindow window_of(std::span<const DirectCell> cells);

// The Morton code of a cell within its window: the key of the canonical
// order below and of the lattice point coder's order.
std::uint64_t window_code(const DirectCell& cell, const DirectWindow& window);

// Sorted in Morton order of their window cells with duplicates removed: the
// canonical order of a tile's direct points.
void canonical_order(std::vector<DirectCell>& cells, const DirectWindow& window);

// Distinct cells of `window` through the lattice point coder (engine/coding/
// lattice_point_coder.hpp), as offsets from the window's corner; the
// decoder gives `count` of them back in canonical order.
void encode_window_cells(RangeEncoder& encoder, std::span<const DirectCell> cells, const DirectWindow& window);
std::vector<DirectCell> decode_window_cells(RangeDecoder& decoder, std::size_t count, const DirectWindow& window);

}  // namespace sspc::engine
