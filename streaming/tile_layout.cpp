#include "streaming/tile_layout.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "error/error.hpp"

namespace sspc::streaming {

namespace {

// Summed-area table of the cell counts: the count of any rectangle of cells
// in four lookups, so each split costs a binary search, not a scan.
class CountTable {
 public:
  CountTable(std::size_t columns, std::size_t rows, const std::vector<std::uint64_t>& counts)
      : stride_(columns + 1), sums_((columns + 1) * (rows + 1), 0) {
    for (std::size_t r = 0; r < rows; ++r) {
      std::uint64_t row_sum = 0;
      for (std::size_t c = 0; c < columns; ++c) {
        row_sum += counts[r * columns + c];
        sums_[(r + 1) * stride_ + c + 1] = sums_[r * stride_ + c + 1] + row_sum;
      }
    }
  }

  std::uint64_t sum(const CellRect& q) const {
    return at(q.column_end, q.row_end) - at(q.column_begin, q.row_end) -
           at(q.column_end, q.row_begin) + at(q.column_begin, q.row_begin);
  }

 private:
  std::uint64_t at(std::size_t column, std::size_t row) const { return sums_[row * stride_ + column]; }

  std::size_t stride_;
  std::vector<std::uint64_t> sums_;
};

std::size_t& begin_of(CellRect& q, int axis) { return axis == 0 ? q.column_begin : q.row_begin; }
std::size_t& end_of(CellRect& q, int axis) { return axis == 0 ? q.column_end : q.row_end; }

// Across the longer side, measured in file units; a side one cell long
// cannot be cut.
int split_axis(const CellGrid& cells, const CellRect& q) {
  const std::size_t columns = q.column_end - q.column_begin;
  const std::size_t rows = q.row_end - q.row_begin;
  if (columns == 1) return 1;
  if (rows == 1) return 0;
  const double width = cells.edge(0, q.column_end) - cells.edge(0, q.column_begin);
  const double height = cells.edge(1, q.row_end) - cells.edge(1, q.row_begin);
  return width >= height ? 0 : 1;
}

// Products of a count and a tile count: past 64 bits for huge inputs.
__extension__ using Wide = unsigned __int128;

// The cell line strictly inside `q` along `axis` that leaves closest to
// `parts_low` of `parts` equal shares below it; ties go to the lower line.
// Cutting a rectangle that needs k tiles into floor(k/2) and ceil(k/2)
// tiles' worth (rather than in halves) makes every tile hold close to
// total / k: tiles come out near the target whatever the input's size,
// which keeps peak memory flat in it.
std::size_t split_line(const CountTable& table, CellRect q, int axis, std::uint64_t parts,
                       std::uint64_t parts_low) {
  const std::uint64_t total = table.sum(q);
  const auto low_sum = [&](std::size_t k) {
    CellRect low = q;
    end_of(low, axis) = k;
    return table.sum(low);
  };
  // Distance from the wanted split, scaled by `parts` to stay in integers.
  const auto miss = [&](std::size_t k) {
    const Wide have = static_cast<Wide>(low_sum(k)) * parts;
    const Wide want = static_cast<Wide>(total) * parts_low;
    return have > want ? have - want : want - have;
  };
  // First line with at least the wanted share below it.
  std::size_t lo = begin_of(q, axis) + 1, hi = end_of(q, axis) - 1;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (static_cast<Wide>(low_sum(mid)) * parts >=
        static_cast<Wide>(total) * parts_low)
      hi = mid;
    else
      lo = mid + 1;
  }
  if (lo > begin_of(q, axis) + 1 && miss(lo - 1) <= miss(lo)) return lo - 1;
  return lo;
}

std::vector<CellRect> split_by_count(const CellGrid& cells, const CountTable& table,
                                     std::uint64_t target_points) {
  std::vector<CellRect> tiles;
  std::vector<CellRect> pending{CellRect{0, cells.columns(), 0, cells.rows()}};
  while (!pending.empty()) {
    const CellRect q = pending.back();
    pending.pop_back();
    const bool single_cell = q.column_end - q.column_begin == 1 && q.row_end - q.row_begin == 1;
    if (single_cell || table.sum(q) <= target_points) {
      tiles.push_back(q);
      continue;
    }
    const int axis = split_axis(cells, q);
    const std::uint64_t total = table.sum(q);
    const std::uint64_t parts = (total + target_points - 1) / target_points;
    const std::size_t line = split_line(table, q, axis, parts, parts / 2);
    CellRect low = q, high = q;
    end_of(low, axis) = line;
    begin_of(high, axis) = line;
    pending.push_back(high);  // popped after the lower half and all of its tiles
    pending.push_back(low);
  }
  return tiles;
}

}  // namespace

TileLayout::TileLayout(const CellGrid& cells, std::vector<CellRect> tiles)
    : cells_(cells), tiles_(std::move(tiles)), cell_tile_(cells.cell_count(), 0) {
  for (std::size_t t = 0; t < tiles_.size(); ++t) {
    const CellRect& q = tiles_[t];
    for (std::size_t r = q.row_begin; r < q.row_end; ++r)
      for (std::size_t c = q.column_begin; c < q.column_end; ++c)
        cell_tile_[cells_.index(c, r)] = static_cast<std::uint32_t>(t);
  }
}

TileLayout TileLayout::balanced(const CellGrid& cells, const std::vector<std::uint64_t>& cell_counts,
                                std::uint64_t target_points) {
  if (target_points == 0)
    throw Error(ErrorCode::InvalidArgument, "tile layout: target points per tile must be at least 1");
  if (cell_counts.size() != cells.cell_count())
    throw Error(ErrorCode::InvalidArgument, "tile layout: " + std::to_string(cell_counts.size()) +
                                                " cell counts for " + std::to_string(cells.cell_count()) +
                                                " cells");
  const CountTable table(cells.columns(), cells.rows(), cell_counts);
  return TileLayout(cells, split_by_count(cells, table, target_points));
}

TileBox TileLayout::box(std::size_t tile) const {
  const CellRect& q = tiles_[tile];
  TileBox b;
  b.min = {cells_.edge(0, q.column_begin), cells_.edge(1, q.row_begin), cells_.min()[2]};
  b.max = {cells_.edge(0, q.column_end), cells_.edge(1, q.row_end), cells_.max()[2]};
  return b;
}

bool TileLayout::grown_contains(std::size_t tile, double x, double y, double halo) const {
  const CellRect& q = tiles_[tile];
  return x >= cells_.edge(0, q.column_begin) - halo && x <= cells_.edge(0, q.column_end) + halo &&
         y >= cells_.edge(1, q.row_begin) - halo && y <= cells_.edge(1, q.row_end) + halo;
}

void TileLayout::halo_tiles(double x, double y, double halo, std::vector<std::size_t>& out) const {
  halo_tiles(tile_of(x, y), x, y, halo, out);
}

void TileLayout::halo_tiles(std::size_t own, double x, double y, double halo,
                            std::vector<std::size_t>& out) const {
  out.clear();
  // Most points of a tile lie deeper inside it than the halo. Every other
  // tile is cut off from the own one along some axis, beyond its edge, so
  // the rounded edge +- halo that grown_contains compares with is no nearer
  // than the own tile's: past those, no grown box reaches the point.
  const CellRect& q = tiles_[own];
  if (x > cells_.edge(0, q.column_begin) + halo && x < cells_.edge(0, q.column_end) - halo &&
      y > cells_.edge(1, q.row_begin) + halo && y < cells_.edge(1, q.row_end) - halo)
    return;
  // Candidate cells are widened by one to absorb rounding of v +- halo and
  // the closed grown edge that a point exactly at the halo distance sits on;
  // the exact test below decides.
  const auto span = [&](int axis, double v, std::size_t last) {
    const std::size_t lo = cells_.cell(axis, v - halo), hi = cells_.cell(axis, v + halo);
    return std::pair<std::size_t, std::size_t>{lo > 0 ? lo - 1 : 0, std::min(hi + 1, last)};
  };
  const auto [c_first, c_last] = span(0, x, cells_.columns() - 1);
  const auto [r_first, r_last] = span(1, y, cells_.rows() - 1);
  for (std::size_t r = r_first; r <= r_last; ++r)
    for (std::size_t c = c_first; c <= c_last; ++c) {
      const std::size_t t = cell_tile_[cells_.index(c, r)];
      if (t != own && std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
    }
  if (out.empty()) return;
  out.erase(std::remove_if(out.begin(), out.end(),
                           [&](std::size_t t) { return !grown_contains(t, x, y, halo); }),
            out.end());
  std::sort(out.begin(), out.end());
}

}  // namespace sspc::streaming
