#pragma once
// The tiles pass 1 buckets points into: rectangles of CellGrid cells that
// follow the point count, so a dense spot (a spinning LiDAR's position, a
// city block) is cut finer than open ground and no tile holds many times
// the target.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "streaming/cell_grid.hpp"

namespace sspc::streaming {

// A tile's own box. x and y are half-open [min, max) except on the layout's
// outer upper edges, which are closed so the bbox maximum has a home; z is
// the cloud's whole vertical extent.
struct TileBox {
  std::array<double, 3> min{};
  std::array<double, 3> max{};
};

// Columns [column_begin, column_end) by rows [row_begin, row_end) of cells.
struct CellRect {
  std::size_t column_begin = 0;
  std::size_t column_end = 1;
  std::size_t row_begin = 0;
  std::size_t row_end = 1;
};

class TileLayout {
 public:
  // Splits the grid's extent k-d style: a rectangle of cells holding more
  // than `target_points` of the counted points is cut, across its longer
  // side, at the cell line that best halves its count, until every tile
  // holds at most `target_points` or is a single cell. Tiles are numbered
  // depth first, lower half first, so the layout depends on the counts
  // alone. `cell_counts` holds one count per cell, indexed as
  // CellGrid::index. Throws InvalidArgument for a zero target or a count
  // vector of the wrong size.
  static TileLayout balanced(const CellGrid& cells, const std::vector<std::uint64_t>& cell_counts,
                             std::uint64_t target_points);

  std::size_t tile_count() const { return tiles_.size(); }
  const CellGrid& cells() const { return cells_; }
  const CellRect& cell_rect(std::size_t tile) const { return tiles_[tile]; }
  TileBox box(std::size_t tile) const;
  // The box of all tiles together: the bbox the cells were made for.
  TileBox extent() const { return {cells_.min(), cells_.max()}; }

  // The tile owning (x, y); coordinates outside the extent clamp to its border.
  std::size_t tile_of(double x, double y) const {
    return cell_tile_[cells_.cell_of(x, y)];
  }
  // Replaces `out` with the tiles, other than tile_of(x, y), whose box grown
  // by `halo` on every x-y side (closed) contains (x, y); ascending order.
  // Fast while `halo` is at most the cell width the grid was made for.
  void halo_tiles(double x, double y, double halo, std::vector<std::size_t>& out) const;
  // The same, for a caller that knows `own` is tile_of(x, y).
  void halo_tiles(std::size_t own, double x, double y, double halo, std::vector<std::size_t>& out) const;

 private:
  TileLayout(const CellGrid& cells, std::vector<CellRect> tiles);
  bool grown_contains(std::size_t tile, double x, double y, double halo) const;

  CellGrid cells_;
  std::vector<CellRect> tiles_;
  std::vector<std::uint32_t> cell_tile_;  // per cell, CellGrid::index order
};

}  // namespace sspc::streaming
