#pragma once
// Lattice cells in a given order, each coded from the one before: a
// scanner's order, where the next point lies a steady step on. Used by kept
// points in sequence and by the direct stream's sequence form
// (docs/format.md, "Kept points" and "Tile payload").
//
// For every cell after the first and every axis: its step from the cell
// before less a prediction (x and y: the median of the last five steps, or
// the last while fewer were seen; z: see ZPrediction), through a
// ResidualModel of context (s, c): s = min(bit width of the axis's last
// step, 10); c = min(w(last x residual), 4) for x, min(w(r_x), 6) for y,
// min(w(r_x) + w(r_y), 8) for z, w the bit width of |residual| coded before
// at that point.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/codec/direct_lattice.hpp"
#include "engine/coding/range_coder.hpp"

namespace sspc::engine {

// The z step's prediction. Nearest: toward the z of the nearest in x-y of
// the last four cells (the most recent of equals), which lies on the same
// surface more often than the cell just before. Adaptive: that or the
// median of the last five z steps, whichever has missed less lately (each
// one's |z step - prediction|, summed with the sum before less an eighth
// of it, capped at 2^60; Nearest on a tie): along a scan line over a slope
// the steps repeat, and across lines and edges the nearest cell knows
// better. On the object range scans Adaptive codes 9 % smaller, on the
// airborne scan the same (docs/results.md).
enum class ZPrediction : std::uint8_t { Nearest = 0, Adaptive = 1 };

// Of a tile's direct points, given their cells (one per point) and their
// distinct places in the input: the distinct cells, each once, in the order
// of its first point. `canonical`: the same cells in the canonical order of
// `window` (direct_lattice.hpp), which the result must number. None when
// places repeat, or when the points hold another count of cells.
std::vector<DirectCell> cells_in_order(std::span<const DirectCell> point_cells, std::span<const std::uint32_t> places,
                                       std::span<const DirectCell> canonical, const DirectWindow& window);

// Codes cells[1..] into `coder`; the caller places cells[0]. Stops, and
// returns false, once the coder has emitted more than `budget` bytes (a
// trial that can no longer come in under another form's size).
bool encode_cell_steps(RangeEncoder& coder, std::span<const DirectCell> cells, ZPrediction z,
                       std::size_t budget = SIZE_MAX);

// The `count` cells from `first` on (first included), each axis of each
// within [0, largest] (<= kMaxDirectCell); a step past that, or a stream
// that ends early, fails through `decoder`.
std::vector<DirectCell> decode_cell_steps(RangeDecoder& decoder, const DirectCell& first, std::size_t count,
                                          std::uint64_t largest, ZPrediction z);

}  // namespace sspc::engine
