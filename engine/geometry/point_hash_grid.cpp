#include "engine/geometry/point_hash_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "error/error.hpp"

namespace sspc::engine {

namespace {

// 21 bits per axis in a key: cells are widened until the points' extent
// fits, which costs a crowded grid only on clouds 2 million cells wide.
constexpr std::int64_t kAxisCells = std::int64_t{1} << 21;

std::uint64_t mix(std::uint64_t k) {
  // splitmix64's finaliser: neighbouring cells land far apart in the table.
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ULL;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebULL;
  return k ^ (k >> 31);
}

// Points per piece of the parallel parts of a build.
constexpr std::size_t kBuildPiece = 16384;

}  // namespace

// Pieces of at most kBuildPiece points, each within one part.
std::vector<PointHashGrid::BuildPiece> PointHashGrid::build_pieces(std::span<const std::span<const double>> parts) {
  std::vector<BuildPiece> pieces;
  std::size_t first = 0;
  for (const std::span<const double> part : parts) {
    const std::size_t n = part.size() / 3;
    for (std::size_t b = 0; b < n; b += kBuildPiece)
      pieces.push_back({part.data() + 3 * b, first + b, std::min(kBuildPiece, n - b)});
    first += n;
  }
  return pieces;
}

PointHashGrid::PointHashGrid(std::span<const double> xyz, double radius, const PieceRunner& run,
                             std::pmr::memory_resource* memory)
    : slots_(memory), starts_(memory), order_(memory), by_cell_(memory) {
  build(std::span<const std::span<const double>>(&xyz, 1), radius, run);
  xyz_ = xyz.subspan(0, 3 * size());
}

PointHashGrid::PointHashGrid(std::span<const std::span<const double>> parts, double radius, const PieceRunner& run,
                             std::pmr::memory_resource* memory)
    : slots_(memory), starts_(memory), order_(memory), by_cell_(memory) {
  const Placement placed = build(parts, radius, run);
  by_cell_.resize(3 * size());
  // Three moves a point, not a call to memmove each.
  run_pieces(run, placed.pieces.size(), [&](std::size_t p) {
    const BuildPiece& piece = placed.pieces[p];
    for (std::size_t j = 0; j < piece.count; ++j) {
      double* to = &by_cell_[3 * placed.position[piece.first + j]];
      const double* from = piece.xyz + 3 * j;
      to[0] = from[0];
      to[1] = from[1];
      to[2] = from[2];
    }
  });
}

void PointHashGrid::copy_points(std::span<double> out) const {
  if (out.size() != 3 * size()) throw Error(ErrorCode::Internal, "PointHashGrid: copying points to a wrong size");
  if (by_cell_.empty()) {
    std::copy(xyz_.begin(), xyz_.end(), out.begin());
    return;
  }
  for (std::size_t k = 0; k < order_.size(); ++k)
    std::copy_n(&by_cell_[3 * k], 3, &out[3 * static_cast<std::size_t>(order_[k])]);
}

PointHashGrid::Placement PointHashGrid::build(std::span<const std::span<const double>> parts, double radius,
                                              const PieceRunner& run) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw Error(ErrorCode::Internal, "PointHashGrid needs a positive, finite radius");
  std::size_t n = 0;
  for (const std::span<const double> part : parts) n += part.size() / 3;
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::LimitExceeded, "PointHashGrid: more than 2^32 points");
  Placement placed{build_pieces(parts), UntouchedVector<std::uint64_t>(n, order_.get_allocator().resource())};
  const std::vector<BuildPiece>& pieces = placed.pieces;
  const auto over_pieces = [&](auto&& body) {
    run_pieces(run, pieces.size(), [&](std::size_t p) { body(pieces[p]); });
  };
  double max[3];
  find_bounds(pieces, run, max);
  // Twice the radius: a query spans 2 cells per axis, and a probe costs more
  // than the few more points a wider cell holds.
  cell_ = 2 * radius;
  for (int a = 0; a < 3 && n > 0; ++a) cell_ = std::max(cell_, (max[a] - min_[a]) / (kAxisCells - 2));
  per_cell_ = 1 / cell_;
  for (int a = 0; a < 3; ++a) cells_[a] = n > 0 ? static_cast<std::int64_t>((max[a] - min_[a]) / cell_) + 1 : 0;

  // Each point's block key, then its cell's number (block and cell in the
  // block), then its position in cell order: all the placing below needs.
  std::pmr::memory_resource* const memory = order_.get_allocator().resource();
  UntouchedVector<std::uint64_t>& key_then_cell = placed.position;
  UntouchedVector<std::uint8_t> local(n, memory);
  over_pieces([&](const BuildPiece& piece) {
    for (std::size_t j = 0; j < piece.count; ++j) {
      const CellAddress at = address_of(piece.xyz + 3 * j);
      key_then_cell[piece.first + j] = at.block_key;
      local[piece.first + j] = static_cast<std::uint8_t>(at.local);
    }
  });
  // Blocks are numbered in order of first sight, and each cell's points
  // kept in input order: one pass in order, which mostly meets the block of
  // the point before.
  UntouchedVector<std::uint32_t> counts(memory);
  slots_.assign(16, Slot{});
  std::uint64_t last_key = kEmpty;
  std::uint32_t last_block = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (key_then_cell[i] != last_key) {
      last_key = key_then_cell[i];
      last_block = insert(last_key);
      if (counts.size() < std::size_t{blocks_} * kBlockCells) counts.resize(std::size_t{blocks_} * kBlockCells, 0);
    }
    key_then_cell[i] = std::uint64_t{last_block} * kBlockCells + local[i];
    ++counts[key_then_cell[i]];
  }
  starts_.assign(counts.size() + 1, 0);
  for (std::size_t k = 0; k < counts.size(); ++k) starts_[k + 1] = starts_[k] + counts[k];
  UntouchedVector<std::uint32_t>& next = counts;
  std::copy(starts_.begin(), starts_.end() - 1, next.begin());
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t at = next[key_then_cell[i]]++;
    order_[at] = static_cast<std::uint32_t>(i);
    key_then_cell[i] = at;
  }
  return placed;
}

void PointHashGrid::find_bounds(std::span<const BuildPiece> pieces, const PieceRunner& run, double max[3]) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  // Per piece, then over pieces: minima and maxima come out the same in any order.
  std::vector<std::array<double, 6>> piece_bounds(pieces.size(), {inf, inf, inf, -inf, -inf, -inf});
  run_pieces(run, pieces.size(), [&](std::size_t p) {
    std::array<double, 6>& b = piece_bounds[p];
    for (std::size_t j = 0; j < pieces[p].count; ++j)
      for (int a = 0; a < 3; ++a) {
        b[a] = std::min(b[a], pieces[p].xyz[3 * j + a]);
        b[3 + a] = std::max(b[3 + a], pieces[p].xyz[3 * j + a]);
      }
  });
  for (int a = 0; a < 3; ++a) {
    min_[a] = inf;
    max[a] = -inf;
    for (const auto& b : piece_bounds) {
      min_[a] = std::min(min_[a], b[a]);
      max[a] = std::max(max[a], b[3 + a]);
    }
  }
}

PointHashGrid::CellAddress PointHashGrid::address_of(const double* p) const {
  std::int64_t c[3];
  for (int a = 0; a < 3; ++a)
    c[a] = std::min<std::int64_t>(static_cast<std::int64_t>((p[a] - min_[a]) / cell_), cells_[a] - 1);
  return address(c);
}

std::uint32_t PointHashGrid::insert(std::uint64_t key) {
  if (2 * (std::size_t{blocks_} + 1) > slots_.size()) {
    UntouchedVector<Slot> old(2 * slots_.size(), Slot{}, slots_.get_allocator());
    old.swap(slots_);
    for (const Slot& s : old)
      if (s.key != kEmpty) *probe(s.key) = s;
  }
  Slot* s = probe(key);
  if (s->key == kEmpty) *s = Slot{key, blocks_++};
  return s->block;
}

PointHashGrid::Slot* PointHashGrid::probe(std::uint64_t key) {
  const std::size_t mask = slots_.size() - 1;
  std::size_t h = mix(key) & mask;
  while (slots_[h].key != kEmpty && slots_[h].key != key) h = (h + 1) & mask;
  return &slots_[h];
}

bool PointHashGrid::cell_range(const double* query, double radius, QueryCells& cells) const {
  if (size() == 0 || !(radius >= 0)) return false;
  // A point exactly `radius` away must not fall to a cell the rounding of
  // these sums left out: the range is padded by a millionth of a cell, far
  // above the few ulps of a cell count (2^21 at most) the offsets round by
  // (multiplied by the cell's inverse here, where a point's cell divides;
  // that rounds by an ulp more); a wider range only reads a cell more. The
  // truncations below are floors where they are taken (the values are not
  // negative), which spares the floors' calls.
  constexpr double kRangeSlack = 1e-6;
  const double reach = radius * per_cell_ + kRangeSlack;
  cells.inside = true;
  for (int a = 0; a < 3; ++a) {
    const double at = (query[a] - min_[a]) * per_cell_;
    const double last = static_cast<double>(cells_[a] - 1);
    const double from = at - reach, to = at + reach;
    if (!(to >= 0) || !(from < last + 1)) return false;  // NaN too
    cells.at[a] = at;
    cells.lo[a] = from > 0 ? static_cast<std::int64_t>(from) : 0;
    cells.hi[a] = to < last ? static_cast<std::int64_t>(to) : cells_[a] - 1;
    // Far off for a wide radius: then at may not fit a cell number.
    const bool in_range = at >= 0 && at < last + 1;
    const std::int64_t h = in_range ? static_cast<std::int64_t>(at) : 0;
    cells.inside = cells.inside && in_range && h >= cells.lo[a] && h <= cells.hi[a];
    cells.home[a] = h;
  }
  return true;
}

bool PointHashGrid::wider_than_grid(const std::int64_t lo[3], const std::int64_t hi[3]) const {
  // In doubles: three axes of 2^21 cells overflow a signed product.
  double cells = 1;
  for (int a = 0; a < 3; ++a) cells *= static_cast<double>(hi[a] - lo[a] + 1);
  return cells > static_cast<double>(starts_.size());
}

PointHashGrid::CellAddress PointHashGrid::address(const std::int64_t cell[3]) const {
  constexpr std::int64_t low = (1 << kBlockBits) - 1;
  std::uint64_t key = 0;
  std::uint32_t local = 0;
  for (int a = 0; a < 3; ++a) {
    key |= static_cast<std::uint64_t>(cell[a] >> kBlockBits) << (21 * a);
    local |= static_cast<std::uint32_t>(cell[a] & low) << (kBlockBits * a);
  }
  return {key, local};
}

std::uint32_t PointHashGrid::find(std::uint64_t key) const {
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t h = mix(key) & mask;; h = (h + 1) & mask) {
    const Slot& s = slots_[h];
    if (s.key == key) return s.block;
    if (s.key == kEmpty) return kNoBlock;
  }
}

PointHashGrid::Span PointHashGrid::cell_points(const std::int64_t cell[3], BlockLookup& last) const {
  const CellAddress at = address(cell);
  if (at.block_key != last.key) last = {at.block_key, find(at.block_key)};
  const std::uint32_t block = last.block;
  if (block == kNoBlock) return {};
  const std::size_t k = std::size_t{block} * kBlockCells + at.local;
  return {starts_[k], starts_[k + 1]};
}

void PointHashGrid::rehome(const QueryCells& cells, QueryCache& cache) {
  if (!cells.inside) return;
  if (cache.set && cache.home[0] == cells.home[0] && cache.home[1] == cells.home[1] && cache.home[2] == cells.home[2])
    return;
  for (int a = 0; a < 3; ++a) cache.home[a] = cells.home[a];
  cache.set = true;
  cache.known = 0;
}

PointHashGrid::Span PointHashGrid::remember(const std::int64_t cell[3], BlockLookup& last, QueryCache& cache,
                                             int at) const {
  const Span span = cell_points(cell, last);
  if (at >= 0) {
    cache.spans[at] = span;
    cache.known |= std::uint32_t{1} << at;
  }
  return span;
}

// Kept small (the lookup itself apart, in remember) so that the queries
// take it in line.
inline PointHashGrid::Span PointHashGrid::cell_points(const std::int64_t cell[3], BlockLookup& last,
                                                      QueryCache& cache) const {
  const std::int64_t dx = cell[0] - cache.home[0] + 1, dy = cell[1] - cache.home[1] + 1,
                     dz = cell[2] - cache.home[2] + 1;
  const bool near = cache.set && dx >= 0 && dx <= 2 && dy >= 0 && dy <= 2 && dz >= 0 && dz <= 2;
  const int at = near ? static_cast<int>(dx + 3 * dy + 9 * dz) : -1;
  if (near && (cache.known >> at & 1)) return cache.spans[at];
  return remember(cell, last, cache, at);
}

bool PointHashGrid::any_within(const double* query, double radius) const {
  QueryCache cache;
  return any_within(query, radius, cache);
}

bool PointHashGrid::any_within(const double* query, double radius, QueryCache& cache) const {
  QueryCells cells;
  if (!cell_range(query, radius, cells)) return false;
  const std::int64_t* lo = cells.lo;
  const std::int64_t* hi = cells.hi;
  const double r_sq = radius * radius;
  const auto hit_among = [&](Span s) {
    for (std::uint32_t k = s.begin; k < s.end; ++k)
      if (squared_distance(k, query) <= r_sq) return true;
    return false;
  };
  if (wider_than_grid(lo, hi)) return hit_among({0, static_cast<std::uint32_t>(size())});
  BlockLookup last;
  rehome(cells, cache);
  const auto hit_in = [&](const std::int64_t c[3]) { return hit_among(cell_points(c, last, cache)); };
  // The query's own cell first: on a surface sampled finer than the
  // radius, it nearly always answers.
  const bool inside = cells.inside;
  const std::int64_t* home = cells.home;
  if (inside && hit_in(home)) return true;
  std::int64_t c[3];
  for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
    for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
      for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0])
        if (!(inside && c[0] == home[0] && c[1] == home[1] && c[2] == home[2]) && hit_in(c)) return true;
  return false;
}

void PointHashGrid::gather_within(const double* query, double radius, std::vector<std::uint32_t>& out) const {
  gather_within(query, radius, out, nullptr);
}

void PointHashGrid::gather_within(const double* query, double radius, std::vector<std::uint32_t>& out,
                                  std::vector<std::size_t>* run_ends) const {
  QueryCells cells;
  if (!cell_range(query, radius, cells)) return;
  const double r_sq = radius * radius;
  // Every point of a cell is written, and kept by advancing past it.
  const auto sweep = [&](Span span) {
    std::size_t kept = out.size();
    out.resize(kept + (span.end - span.begin));
    for (std::uint32_t k = span.begin; k < span.end; ++k) {
      out[kept] = order_[k];
      kept += squared_distance(k, query) <= r_sq;
    }
    out.resize(kept);
  };
  if (wider_than_grid(cells.lo, cells.hi)) return sweep({0, static_cast<std::uint32_t>(size())});
  std::int64_t c[3];
  BlockLookup last;
  for (c[2] = cells.lo[2]; c[2] <= cells.hi[2]; ++c[2])
    for (c[1] = cells.lo[1]; c[1] <= cells.hi[1]; ++c[1])
      for (c[0] = cells.lo[0]; c[0] <= cells.hi[0]; ++c[0]) {
        sweep(cell_points(c, last));
        if (run_ends) run_ends->push_back(out.size());
      }
}

void PointHashGrid::gather_within_in_order(const double* query, double radius, std::vector<std::uint32_t>& out,
                                           std::vector<std::uint32_t>& scratch) const {
  out.clear();
  std::vector<std::size_t> ends;
  gather_within(query, radius, out, &ends);
  if (ends.empty()) {  // every point read in one sweep (a radius wider than the grid)
    std::sort(out.begin(), out.end());
    return;
  }
  // Merged pairwise, run after run, between out and the scratch.
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());  // empty cells
  scratch.resize(out.size());
  while (ends.size() > 1) {
    std::size_t begin = 0, merged = 0;
    for (std::size_t r = 0; r < ends.size(); r += 2) {
      const std::size_t middle = ends[r], end = r + 1 < ends.size() ? ends[r + 1] : middle;
      std::merge(out.begin() + static_cast<std::ptrdiff_t>(begin), out.begin() + static_cast<std::ptrdiff_t>(middle),
                 out.begin() + static_cast<std::ptrdiff_t>(middle), out.begin() + static_cast<std::ptrdiff_t>(end),
                 scratch.begin() + static_cast<std::ptrdiff_t>(begin));
      ends[merged++] = end;
      begin = end;
    }
    ends.resize(merged);
    out.swap(scratch);
  }
}

std::size_t PointHashGrid::nearest_within(const double* query, double radius, std::size_t k,
                                          std::vector<Neighbour>& out) const {
  return nearest_counted(query, radius, k, out).within;
}

PointHashGrid::WithinCount PointHashGrid::nearest_counted(const double* query, double radius, std::size_t k,
                                                          std::vector<Neighbour>& out) const {
  // Every point of the cells read is written and kept when within, without
  // a branch each (about one in four is, at random), by its position in
  // cell order until the sweep is done.
  WithinCount c;
  std::size_t within = 0;
  const double r_sq = radius * radius;
  const auto sweep = [&](Span span) {
    if (out.size() < within + (span.end - span.begin)) out.resize(2 * (within + (span.end - span.begin)));
    for (std::uint32_t at = span.begin; at < span.end; ++at) {
      const double d = squared_distance(at, query);
      out[within] = {at, d};
      within += d <= r_sq;
      c.coincident += d == 0;
    }
  };
  QueryCells cells;
  if (cell_range(query, radius, cells)) {
    if (wider_than_grid(cells.lo, cells.hi)) {
      sweep({0, static_cast<std::uint32_t>(size())});
    } else {
      // A cell whose bound exceeds the radius holds no point within it.
      BlockLookup last;
      cells_within(cells, r_sq, false, [&](const std::int64_t cell[3]) { sweep(cell_points(cell, last)); });
    }
  }
  out.resize(within);
  for (Neighbour& q : out) q.index = order_[q.index];
  const auto nearer = [](const Neighbour& a, const Neighbour& b) {
    return a.squared_distance < b.squared_distance ||
           (a.squared_distance == b.squared_distance && a.index < b.index);
  };
  c.within = out.size();
  // The k nearest by insertion into the sorted first k: a handful kept of
  // a few dozen, where a heap's selection branched on every comparison.
  const std::size_t kept = std::min(k, c.within);
  if (kept == 0) out.clear();
  for (std::size_t j = 1; j < out.size(); ++j) {
    if (j >= kept && !nearer(out[j], out[kept - 1])) continue;
    const Neighbour q = out[j];
    std::size_t at = std::min(j, kept - 1);
    while (at > 0 && nearer(q, out[at - 1])) {
      out[at] = out[at - 1];
      --at;
    }
    out[at] = q;
  }
  out.resize(kept);
  return c;
}

double PointHashGrid::axis_gap(double at, std::int64_t cell, int axis) const {
  // A point's cell is its coordinate's offset from min_ over cell_,
  // truncated (and clamped into the last cell): in exact arithmetic it lies
  // in [c, c + 1) cells, or beyond the last one. The offsets round by a
  // few ulps of the cell count (2^21 at most), far below the slack taken
  // off each gap.
  constexpr double kCellSlack = 1e-6;
  double gap = 0;
  if (at < static_cast<double>(cell))
    gap = static_cast<double>(cell) - at;
  else if (at > static_cast<double>(cell + 1) && cell + 1 < cells_[axis])
    gap = at - static_cast<double>(cell + 1);
  gap = std::max(0.0, gap - kCellSlack) * cell_;
  return gap * gap;
}

bool PointHashGrid::within_two_cells(const QueryCells& cells) {
  return cells.inside && cells.hi[0] - cells.lo[0] <= 1 && cells.hi[1] - cells.lo[1] <= 1 &&
         cells.hi[2] - cells.lo[2] <= 1;
}

std::optional<Neighbour> PointHashGrid::nearest_one(const double* query, double radius) const {
  QueryCache cache;
  return nearest_one(query, radius, cache);
}

std::optional<Neighbour> PointHashGrid::nearest_one(const double* query, double radius, QueryCache& cache) const {
  QueryCells cells;
  if (!cell_range(query, radius, cells)) return std::nullopt;
  // The best so far as its position in cell order and squared distance,
  // starting from the radius itself: a point at r_sq is within (inclusive)
  // until one is found. Of equally near points the one of smallest index,
  // as nearest_within orders them; the index is read only for such ties,
  // and for the answer.
  double best_sq = radius * radius;
  std::uint32_t best_at = 0;
  bool found = false;
  // Selects rather than branches: which point is nearest is a coin toss
  // from one to the next.
  const auto sweep = [&](Span span) {
    for (std::uint32_t k = span.begin; k < span.end; ++k) {
      const double d = squared_distance(k, query);
      const bool tie = d == best_sq && (!found || order_[k] < order_[best_at]);
      const bool take = d < best_sq || tie;
      best_at = take ? k : best_at;
      best_sq = take ? d : best_sq;
      found = found || take;
    }
  };
  if (wider_than_grid(cells.lo, cells.hi)) {
    sweep({0, static_cast<std::uint32_t>(size())});
  } else {
    BlockLookup last;
    // The query's own cell first: on a surface sampled finer than the
    // radius it holds the nearest point, and most other cells then lie
    // too far to be read.
    rehome(cells, cache);
    if (cells.inside) sweep(cell_points(cells.home, last, cache));
    // A cell strictly farther than the best (or than the radius, before
    // one is found) holds no point nearer or as near.
    const auto read = [&](const std::int64_t c[3]) {
      sweep(cell_points(c, last, cache));
      return false;
    };
    if (within_two_cells(cells))
      around_home(cells, best_sq, read);
    else
      cells_within(cells, best_sq, cells.inside, read);
  }
  if (!found) return std::nullopt;
  return Neighbour{order_[best_at], best_sq};
}

std::size_t PointHashGrid::occupied_cells() const {
  std::size_t occupied = 0;
  for (std::size_t k = 0; k + 1 < starts_.size(); ++k) occupied += starts_[k + 1] > starts_[k];
  return occupied;
}

}  // namespace sspc::engine
