#pragma once
// The regular x-y grid of square tiles that pass 1 of the out-of-core
// pipeline buckets points into. z is not split: scans at city scale are
// mostly 2.5D, so splitting the vertical extent would only cut surfaces into
// thin slabs without bounding the tile population any better.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sspc::streaming {

// A tile's own box. x and y are half-open [min, max) except on the grid's
// outer upper edges, which are closed so the bbox maximum has a home; z is
// the cloud's whole vertical extent.
struct TileBox {
  std::array<double, 3> min{};
  std::array<double, 3> max{};
};

class TileGrid {
 public:
  // Upper bound on the number of tiles, so per-tile bookkeeping stays small.
  static constexpr std::size_t kMaxTiles = std::size_t{1} << 20;

  // Throws InvalidArgument for a non-positive or non-finite tile size, zero
  // columns or rows, or more than kMaxTiles tiles.
  TileGrid(std::array<double, 3> origin, double tile_size, std::size_t columns,
           std::size_t rows, double z_max);

  // Square tiles over the x-y extent of the box, sized so a tile holds about
  // `target_points` of the `points` on average; at least one tile. Throws
  // InvalidArgument when target_points is 0, LimitExceeded when more than
  // kMaxTiles tiles would be needed.
  static TileGrid covering(const std::array<double, 3>& bbox_min,
                           const std::array<double, 3>& bbox_max,
                           std::uint64_t points, std::uint64_t target_points);

  std::size_t tile_count() const { return columns_ * rows_; }
  std::size_t columns() const { return columns_; }
  std::size_t rows() const { return rows_; }
  double tile_size() const { return size_; }
  std::size_t index(std::size_t column, std::size_t row) const {
    return row * columns_ + column;
  }

  // The tile owning (x, y); coordinates outside the grid clamp to its border.
  std::size_t tile_of(double x, double y) const;
  TileBox box(std::size_t tile) const;
  // Replaces `out` with the tiles, other than tile_of(x, y), whose box grown
  // by `halo` on every x-y side (closed) contains (x, y); ascending order.
  void halo_tiles(double x, double y, double halo,
                  std::vector<std::size_t>& out) const;

 private:
  double edge(int axis, std::size_t k) const {
    return origin_[axis] + static_cast<double>(k) * size_;
  }
  std::size_t cell(int axis, double v) const;
  bool grown_contains(int axis, std::size_t k, double v, double halo) const;

  std::array<double, 3> origin_;
  double size_;
  std::size_t columns_;
  std::size_t rows_;
  double z_max_;
};

}  // namespace sspc::streaming
