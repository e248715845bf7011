#include "engine/geometry/point_hash_grid.hpp"

#include <algorithm>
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

}  // namespace

PointHashGrid::PointHashGrid(std::span<const double> xyz, double max_radius) : xyz_(xyz) {
  if (!(max_radius > 0) || !std::isfinite(max_radius))
    throw Error(ErrorCode::Internal, "PointHashGrid needs a positive, finite radius");
  const std::size_t n = size();
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::LimitExceeded, "PointHashGrid: more than 2^32 points");
  double max[3];
  for (int a = 0; a < 3; ++a) {
    min_[a] = std::numeric_limits<double>::infinity();
    max[a] = -std::numeric_limits<double>::infinity();
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      min_[a] = std::min(min_[a], xyz[3 * i + a]);
      max[a] = std::max(max[a], xyz[3 * i + a]);
    }
  cell_ = max_radius;
  for (int a = 0; a < 3 && n > 0; ++a) cell_ = std::max(cell_, (max[a] - min_[a]) / (kAxisCells - 2));
  for (int a = 0; a < 3; ++a) cells_[a] = n > 0 ? static_cast<std::int64_t>((max[a] - min_[a]) / cell_) + 1 : 0;

  // Two passes instead of a sort: count the points of every cell in the
  // table, then place them, each cell's points in their input order.
  std::vector<std::uint64_t> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::min<std::int64_t>(static_cast<std::int64_t>((xyz[3 * i + a] - min_[a]) / cell_), cells_[a] - 1);
    keys[i] = key_of(c);
  }
  // Count every cell's points, growing the table to keep it at most half
  // full, then place the points, each cell's in their input order.
  slots_.assign(16, Slot{});
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Slot& s = insert(keys[i], distinct);
    ++s.end;  // a count for now
  }
  std::uint32_t at = 0;
  for (Slot& s : slots_) {
    if (s.key == kEmpty) continue;
    s.begin = at;
    at += s.end;
    s.end = s.begin;
  }
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) order_[probe(keys[i])->end++] = static_cast<std::uint32_t>(i);
}

PointHashGrid::Slot& PointHashGrid::insert(std::uint64_t key, std::size_t& distinct) {
  if (2 * (distinct + 1) > slots_.size()) {
    std::vector<Slot> old(2 * slots_.size(), Slot{});
    old.swap(slots_);
    for (const Slot& s : old)
      if (s.key != kEmpty) *probe(s.key) = s;
  }
  Slot* s = probe(key);
  if (s->key == kEmpty) {
    s->key = key;
    ++distinct;
  }
  return *s;
}

PointHashGrid::Slot* PointHashGrid::probe(std::uint64_t key) {
  const std::size_t mask = slots_.size() - 1;
  std::size_t h = mix(key) & mask;
  while (slots_[h].key != kEmpty && slots_[h].key != key) h = (h + 1) & mask;
  return &slots_[h];
}

bool PointHashGrid::cell_range(const double* query, double radius, std::int64_t lo[3],
                               std::int64_t hi[3]) const {
  if (size() == 0 || !(radius <= cell_)) {
    if (size() > 0 && radius > cell_)
      throw Error(ErrorCode::Internal, "PointHashGrid queried past the radius it was built for");
    return false;
  }
  // A point exactly `radius` away must not fall to a cell the rounding of
  // these sums left out: the range is padded, at worst by one more cell.
  const double reach = radius + 1e-9 * cell_;
  for (int a = 0; a < 3; ++a) {
    const double from = std::floor((query[a] - min_[a] - reach) / cell_);
    const double to = std::floor((query[a] - min_[a] + reach) / cell_);
    if (!(to >= 0) || !(from < static_cast<double>(cells_[a]))) return false;  // NaN too
    lo[a] = static_cast<std::int64_t>(std::max(from, 0.0));
    hi[a] = std::min(static_cast<std::int64_t>(to), cells_[a] - 1);
  }
  return true;
}

std::uint64_t PointHashGrid::key_of(const std::int64_t cell[3]) const {
  return static_cast<std::uint64_t>(cell[0]) | static_cast<std::uint64_t>(cell[1]) << 21 |
         static_cast<std::uint64_t>(cell[2]) << 42;
}

const PointHashGrid::Slot* PointHashGrid::find(std::uint64_t key) const {
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t h = mix(key) & mask;; h = (h + 1) & mask) {
    const Slot& s = slots_[h];
    if (s.key == key) return &s;
    if (s.key == kEmpty) return nullptr;
  }
}

bool PointHashGrid::any_within(const double* query, double radius) const {
  std::int64_t lo[3], hi[3];
  if (!cell_range(query, radius, lo, hi)) return false;
  const double r_sq = radius * radius;
  const auto hit_in = [&](const std::int64_t c[3]) {
    const Slot* s = find(key_of(c));
    if (!s) return false;
    for (std::uint32_t k = s->begin; k < s->end; ++k)
      if (squared_distance(order_[k], query) <= r_sq) return true;
    return false;
  };
  // The query's own cell first: on a surface sampled finer than the
  // radius, it nearly always answers.
  std::int64_t home[3];
  bool inside = true;
  for (int a = 0; a < 3; ++a) {
    home[a] = static_cast<std::int64_t>(std::floor((query[a] - min_[a]) / cell_));
    inside = inside && home[a] >= lo[a] && home[a] <= hi[a];
  }
  if (inside && hit_in(home)) return true;
  std::int64_t c[3];
  for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
    for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
      for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0])
        if (!(inside && c[0] == home[0] && c[1] == home[1] && c[2] == home[2]) && hit_in(c)) return true;
  return false;
}

}  // namespace sspc::engine
