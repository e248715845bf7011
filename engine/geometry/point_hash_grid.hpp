#pragma once
// Points binned into cubic cells of a fixed size, for "is anything within r",
// "everything within r" and "the k nearest within r" queries. Cells are twice
// the radius given at build, so a query of that radius reads 2 x 2 x 2 cells
// (3 along an axis when it sits on a cell border); a wider query reads more,
// and one whose cells outnumber the occupied ones reads every point instead.
// It replaces a k-d tree where queries share one scale (the encoder's
// surface checks, a tile's patch neighbourhoods), at a fraction of the
// build cost. Reads the points of one span where they lie, so they must
// outlive the grid: a copy in cell order cost the encoder two more copies of
// each tile in flight (76 MiB of 322 on the 50 M point city scene) and no
// measurable time. Points given in parts are copied into one span.
//
// Cells are grouped in blocks of 4 x 4 x 4: only blocks are hashed, a
// block's cells are a dense table, and its points' indices lie together,
// so the cells of one query cost about one hash probe and one sweep of the
// index instead of a cache miss each.
#include <cstddef>
#include <cstdint>
#include <memory_resource>
#include <optional>
#include <span>
#include <vector>

#include "engine/geometry/untouched_allocator.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

struct Neighbour {
  std::uint32_t index = 0;
  double squared_distance = 0;
};

class PointHashGrid {
 public:
  // xyz: 3*N doubles, which must outlive the grid. radius (> 0): what most
  // queries ask.
  // run: how the build's per-point passes run (the grid is the same however).
  // memory: where the grid's arrays come from; it must outlive the grid.
  PointHashGrid(std::span<const double> xyz, double radius, const PieceRunner& run = {},
                std::pmr::memory_resource* memory = std::pmr::get_default_resource());
  // The points of all parts, numbered part after part, copied (the parts
  // may go once the grid is built). The copy is kept in cell order, so a
  // query reads the points of a cell where they lie together instead of
  // one at a time through the index (the encoder's surface checks, a
  // nearest-point query per input point).
  PointHashGrid(std::span<const std::span<const double>> parts, double radius, const PieceRunner& run = {},
                std::pmr::memory_resource* memory = std::pmr::get_default_resource());

  std::size_t size() const { return order_.size(); }
  // Every point's index once, cell by cell: an order of queries that reads
  // nearby memory from one query to the next.
  std::span<const std::uint32_t> cell_order() const { return order_; }
  // The points as the grid numbers them, 3 * size() doubles: for a grid
  // over one span that span; a grid over parts holds them in cell order
  // only, and copies them out in its numbering here.
  void copy_points(std::span<double> out) const;
  // The span the grid was built over; empty for a grid over parts.
  std::span<const double> points() const { return xyz_; }
  // Cells that hold a point.
  std::size_t occupied_cells() const;
  double cell_side() const { return cell_; }

  // Position [begin, end) in cell order of a cell's points.
  struct Span {
    std::uint32_t begin = 0, end = 0;
  };
  // What a run of queries near one another shares: the cells around the
  // last query's own cell, each looked up once for the run (queries walked
  // in cell order mostly stay in one cell for several in a row). A cache
  // belongs to one grid and one thread; answers do not depend on it.
  class QueryCache {
   public:
    QueryCache() = default;

   private:
    friend class PointHashGrid;
    std::int64_t home[3] = {0, 0, 0};
    bool set = false;
    std::uint32_t known = 0;  // of the 27 cells around home, bit by bit
    Span spans[27];
  };

  // Whether any point lies within `radius` (inclusive) of `query`.
  bool any_within(const double* query, double radius) const;
  bool any_within(const double* query, double radius, QueryCache& cache) const;
  // Calls visit(index) for every point within `radius` (inclusive), in no
  // particular order.
  template <class Visit>
  void for_each_within(const double* query, double radius, Visit&& visit) const;
  // Appends to `out` the index of every point within `radius` (inclusive),
  // in for_each_within's order: what a visit that collects them gives,
  // written without a branch per point (a point of the cells read is
  // within the radius about a time in four, at random).
  void gather_within(const double* query, double radius, std::vector<std::uint32_t>& out) const;
  // The same points in increasing index order, replacing the contents of
  // `out` (scratch: the merge's). A cell holds its points in index order,
  // so the cells' runs are merged, where a sort would cost more.
  void gather_within_in_order(const double* query, double radius, std::vector<std::uint32_t>& out,
                              std::vector<std::uint32_t>& scratch) const;
  // The k nearest points within `radius` (inclusive), by squared distance,
  // equal ones by index, replace the contents of `out`; returns how many
  // points lie within the radius, k or not.
  std::size_t nearest_within(const double* query, double radius, std::size_t k,
                             std::vector<Neighbour>& out) const;
  // The nearest point within `radius` (inclusive), of equally near ones the
  // one of smallest index: nearest_within(.., 1, ..)'s answer, without
  // gathering every point within reach (cells that cannot hold a point as
  // near as the nearest so far are not read). nullopt when none lies within.
  std::optional<Neighbour> nearest_one(const double* query, double radius) const;
  std::optional<Neighbour> nearest_one(const double* query, double radius, QueryCache& cache) const;
  // How many points lie within `radius` (inclusive) of `query`, and of
  // them how many at squared distance 0 (the query's own copies).
  struct WithinCount {
    std::size_t within = 0;
    std::size_t coincident = 0;
  };
  // nearest_within's answer, and that count, from one visit of the cells.
  WithinCount nearest_counted(const double* query, double radius, std::size_t k, std::vector<Neighbour>& out) const;

 private:
  static constexpr int kBlockBits = 2;  // 4 cells per block and axis
  static constexpr int kBlockCells = 1 << (3 * kBlockBits);
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static constexpr std::uint32_t kNoBlock = ~std::uint32_t{0};
  // A cell's bound, the axes' gaps summed, is shrunk by this before it is
  // compared with a squared distance: the rounding of a point's own
  // squared distance could otherwise put a point within where its cell's
  // bound is not.
  static constexpr double kGapSumShrink = 1 - 1e-9;
  struct Slot {
    std::uint64_t key = kEmpty;  // of a block
    std::uint32_t block = 0;
  };
  // Cell coordinates as the grid addresses them.
  struct CellAddress {
    std::uint64_t block_key;
    std::uint32_t local;  // in the block
  };

  // Where a query falls: its offset from min_ in cells, the cells [lo, hi]
  // per axis that may hold a point within its radius, and its own cell when
  // that lies among them.
  struct QueryCells {
    double at[3];
    std::int64_t lo[3], hi[3];
    std::int64_t home[3];
    bool inside;  // home is set
  };
  // False when no cell may hold a point within radius (NaN queries too).
  bool cell_range(const double* query, double radius, QueryCells& cells) const;
  // Whether the query has its own cell and at most one more cell an axis
  // in range (a radius under half a cell: the encoder's checks).
  static bool within_two_cells(const QueryCells& cells);
  // For such a query: the cells other than its own are its own with some
  // axes moved to the neighbour in range, whose bounds are those axes'
  // gaps summed (shrunk for the rounding of a point's own squared
  // distance). Calls read(cell) for each whose bound does not exceed
  // `limit` as it stands when the cell is reached, until read returns true;
  // returns whether one did.
  template <class Read>
  bool around_home(const QueryCells& cells, const double& limit, Read&& read) const;
  // Calls read(cell) for every cell of [lo, hi] (in z, y, x order) whose
  // bound does not exceed `limit` as it stands when the cell is reached,
  // but the query's own cell when `skip_home`.
  template <class Read>
  void cells_within(const QueryCells& cells, const double& limit, bool skip_home, Read&& read) const;
  // Whether reading the cells [lo, hi] would cost more than reading every point.
  bool wider_than_grid(const std::int64_t lo[3], const std::int64_t hi[3]) const;
  // Calls visit(k, squared distance) for the k-th point in cell order of
  // every point within radius.
  template <class Visit>
  void visit_within(const double* query, double radius, Visit&& visit) const;
  // Along one axis, a lower bound of the squared distance from a query at
  // `at` (its offset from min_ over cell_) to any point the grid put in
  // cell number `cell` (every cell coordinate's rounding allowed for).
  double axis_gap(double at, std::int64_t cell, int axis) const;
  CellAddress address(const std::int64_t cell[3]) const;
  // Of a point (whose cell is clamped into the grid).
  CellAddress address_of(const double* p) const;
  // A stretch of one part's points, for the build's parallel passes.
  struct BuildPiece {
    const double* xyz;  // its first point
    std::size_t first;  // index of that point over all parts
    std::size_t count;
  };
  static std::vector<BuildPiece> build_pieces(std::span<const std::span<const double>> parts);
  // What a build leaves for the points' storage: the pieces it cut, and
  // per point (numbered over all parts) its position in cell order.
  struct Placement {
    std::vector<BuildPiece> pieces;
    UntouchedVector<std::uint64_t> position;
  };
  // Everything but the points' storage.
  Placement build(std::span<const std::span<const double>> parts, double radius, const PieceRunner& run);
  // Sets min_ and max from every point.
  void find_bounds(std::span<const BuildPiece> pieces, const PieceRunner& run, double max[3]);
  // The block of key, or kNoBlock.
  std::uint32_t find(std::uint64_t key) const;
  // The block a query looked up last: the cells of one query mostly share
  // a block, and a hit here spares the hash probe.
  struct BlockLookup {
    std::uint64_t key = kEmpty;  // no block has this key
    std::uint32_t block = kNoBlock;
  };
  Span cell_points(const std::int64_t cell[3], BlockLookup& last) const;
  // The same through a cache whose home is the query's own cell (home:
  // whether the query has one).
  Span cell_points(const std::int64_t cell[3], BlockLookup& last, QueryCache& cache) const;
  // Makes cells.home the cache's home, forgetting the cells of another.
  static void rehome(const QueryCells& cells, QueryCache& cache);
  // A cell looked up and kept in the cache at `at` (-1: not kept).
  Span remember(const std::int64_t cell[3], BlockLookup& last, QueryCache& cache, int at) const;
  // The slot of key, or the empty one where it goes (the table must have room).
  Slot* probe(std::uint64_t key);
  // The block of key, numbered in order of first sight when new.
  std::uint32_t insert(std::uint64_t key);
  // gather_within, and with run_ends, where each cell's points end in out
  // (none when every point is read in one sweep).
  void gather_within(const double* query, double radius, std::vector<std::uint32_t>& out,
                     std::vector<std::size_t>* run_ends) const;
  // Of the k-th point in cell order.
  double squared_distance(std::uint32_t k, const double* q) const {
    const double* p = by_cell_.empty() ? &xyz_[3 * static_cast<std::size_t>(order_[k])] : &by_cell_[3 * std::size_t{k}];
    const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
    return dx * dx + dy * dy + dz * dz;  // the order PointKdTree sums in
  }

  double cell_ = 1;
  double per_cell_ = 1;  // 1 / cell_, for the queries' cell ranges
  double min_[3] = {0, 0, 0};
  std::int64_t cells_[3] = {0, 0, 0};  // per axis
  UntouchedVector<Slot> slots_;        // open addressing, power-of-two size
  std::uint32_t blocks_ = 0;
  // Per block and cell, where its points start in cell order; one more
  // entry at the end.
  UntouchedVector<std::uint32_t> starts_;
  UntouchedVector<std::uint32_t> order_;  // point indices in cell order
  UntouchedVector<double> by_cell_;       // points given in parts, in cell order
  std::span<const double> xyz_;           // the points given in one span
};

template <class Visit>
void PointHashGrid::visit_within(const double* query, double radius, Visit&& visit) const {
  QueryCells cells;
  if (!cell_range(query, radius, cells)) return;
  const std::int64_t* lo = cells.lo;
  const std::int64_t* hi = cells.hi;
  const double r_sq = radius * radius;
  const auto sweep = [&](std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t k = begin; k < end; ++k) {
      const double d = squared_distance(k, query);
      if (d <= r_sq) visit(k, d);
    }
  };
  if (wider_than_grid(lo, hi)) return sweep(0, static_cast<std::uint32_t>(size()));
  std::int64_t c[3];
  BlockLookup last;
  for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
    for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
      for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0]) {
        const Span s = cell_points(c, last);
        sweep(s.begin, s.end);
      }
}

template <class Read>
bool PointHashGrid::around_home(const QueryCells& cells, const double& limit, Read&& read) const {
  std::int64_t side[3];
  double gap[3] = {0, 0, 0};
  int axes = 0;  // bit a: axis a has a neighbour in range
  for (int a = 0; a < 3; ++a) {
    side[a] = cells.lo[a] < cells.home[a] ? cells.lo[a] : cells.hi[a];
    if (side[a] == cells.home[a]) continue;
    gap[a] = axis_gap(cells.at[a], side[a], a);
    axes |= 1 << a;
  }
  for (int moved = 1; moved < 8; ++moved) {
    if ((moved & axes) != moved) continue;
    double bound = 0;
    std::int64_t c[3] = {cells.home[0], cells.home[1], cells.home[2]};
    for (int a = 0; a < 3; ++a)
      if (moved >> a & 1) {
        bound += gap[a];
        c[a] = side[a];
      }
    if (bound * kGapSumShrink > limit) continue;
    if (read(c)) return true;
  }
  return false;
}

template <class Read>
void PointHashGrid::cells_within(const QueryCells& cells, const double& limit, bool skip_home, Read&& read) const {
  std::int64_t c[3];
  for (c[2] = cells.lo[2]; c[2] <= cells.hi[2]; ++c[2]) {
    const double gz = axis_gap(cells.at[2], c[2], 2);
    for (c[1] = cells.lo[1]; c[1] <= cells.hi[1]; ++c[1]) {
      // A row's cells are no nearer than the row.
      const double gyz = gz + axis_gap(cells.at[1], c[1], 1);
      if (gyz * kGapSumShrink > limit) continue;
      for (c[0] = cells.lo[0]; c[0] <= cells.hi[0]; ++c[0]) {
        if (skip_home && c[0] == cells.home[0] && c[1] == cells.home[1] && c[2] == cells.home[2]) continue;
        if ((gyz + axis_gap(cells.at[0], c[0], 0)) * kGapSumShrink > limit) continue;
        read(c);
      }
    }
  }
}

template <class Visit>
void PointHashGrid::for_each_within(const double* query, double radius, Visit&& visit) const {
  visit_within(query, radius, [&](std::uint32_t k, double) { visit(order_[k]); });
}

}  // namespace sspc::engine
