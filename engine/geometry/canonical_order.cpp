#include "engine/geometry/canonical_order.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "engine/geometry/morton.hpp"
#include "error/error.hpp"

namespace sspc::engine {

namespace {

// A point's index with the high 32 bits of its cell's 63-bit code: those
// sort in three passes over 8-byte items, where the whole code took six
// over 16. Points left tied (about one in a cell of a thousandth of the
// box, on a tile's surface) are then ordered by the whole code.
struct KeyedIndex {
  std::uint32_t high;
  std::uint32_t index;
};

constexpr int kCodeBits = 3 * kMortonBits;
constexpr int kHighShift = kCodeBits - 32;

// The cell of every point as a Morton code: cubes, 2^21 of them along the
// longest side of the box of all the points (own and halo).
std::vector<std::uint64_t> morton_codes(std::span<const double> xyz) {
  const std::size_t n = xyz.size() / 3;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<double, 3> lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], xyz[3 * i + a]);
      hi[a] = std::max(hi[a], xyz[3 * i + a]);
    }
  const double side = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.0});
  const double per_unit = side > 0 ? kMortonMaxCell / side : 0.0;
  std::vector<std::uint64_t> codes(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::array<std::uint32_t, 3> cell{};
    // At or above lo, so truncation is the floor.
    for (int a = 0; a < 3; ++a)
      cell[a] = static_cast<std::uint32_t>(std::min((xyz[3 * i + a] - lo[a]) * per_unit, double{kMortonMaxCell}));
    codes[i] = morton_encode(cell[0], cell[1], cell[2]);
  }
  return codes;
}

// Least significant digit first, 11 bits a pass (three for 32 bits, their
// counts in the cache); a pass whose digit is the same for every key is
// skipped. Stable, so equal keys keep their order.
void radix_sort(std::vector<KeyedIndex>::iterator first, std::vector<KeyedIndex>::iterator last,
                std::vector<KeyedIndex>& scratch) {
  const std::size_t n = static_cast<std::size_t>(last - first);
  if (n < 2) return;
  scratch.resize(n);
  KeyedIndex* from = &*first;
  KeyedIndex* to = scratch.data();
  constexpr int kDigitBits = 11;
  constexpr std::uint32_t kDigitMask = (1u << kDigitBits) - 1;
  std::vector<std::size_t> count(std::size_t{1} << kDigitBits);
  for (int shift = 0; shift < 32; shift += kDigitBits) {
    std::fill(count.begin(), count.end(), std::size_t{0});
    for (std::size_t i = 0; i < n; ++i) ++count[(from[i].high >> shift) & kDigitMask];
    if (std::any_of(count.begin(), count.end(), [n](std::size_t c) { return c == n; })) continue;
    std::size_t at = 0;
    for (std::size_t& c : count) {
      const std::size_t here = c;
      c = at;
      at += here;
    }
    for (std::size_t i = 0; i < n; ++i) to[count[(from[i].high >> shift) & kDigitMask]++] = from[i];
    std::swap(from, to);
  }
  if (from != &*first) std::copy(from, from + n, first);
}

// Points whose codes share their high bits, by the whole code, then their
// coordinates, then copy_order.
void order_ties(std::span<const double> xyz, std::span<const std::uint64_t> codes, const CopyOrder& copy_order,
                std::vector<KeyedIndex>::iterator first, std::vector<KeyedIndex>::iterator last) {
  const auto before = [&](const KeyedIndex& a, const KeyedIndex& b) {
    if (codes[a.index] != codes[b.index]) return codes[a.index] < codes[b.index];
    const double* p = &xyz[3 * std::size_t{a.index}];
    const double* q = &xyz[3 * std::size_t{b.index}];
    for (int c = 0; c < 3; ++c)
      if (p[c] != q[c]) return p[c] < q[c];
    return copy_order ? copy_order(a.index, b.index) : false;
  };
  std::stable_sort(first, last, before);
}

void sort_part(std::span<const double> xyz, std::span<const std::uint64_t> codes, const CopyOrder& copy_order,
               std::vector<KeyedIndex>::iterator first, std::vector<KeyedIndex>::iterator last,
               std::vector<KeyedIndex>& scratch) {
  radix_sort(first, last, scratch);
  for (auto run = first; run != last;) {
    auto end = run + 1;
    while (end != last && end->high == run->high) ++end;
    if (end - run > 1) order_ties(xyz, codes, copy_order, run, end);
    run = end;
  }
}

}  // namespace

std::vector<std::uint32_t> canonical_order(std::span<const double> xyz, std::size_t own, const CopyOrder& copy_order) {
  const std::size_t n = xyz.size() / 3;
  if (own > n) throw Error(ErrorCode::Internal, "canonical order: more own points than points");
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::Internal, "canonical order: too many points for 32-bit indices");
  const std::vector<std::uint64_t> codes = morton_codes(xyz);
  std::vector<KeyedIndex> keys(n);
  for (std::size_t i = 0; i < n; ++i)
    keys[i] = {static_cast<std::uint32_t>(codes[i] >> kHighShift), static_cast<std::uint32_t>(i)};
  std::vector<KeyedIndex> scratch;
  const auto split = keys.begin() + static_cast<std::ptrdiff_t>(own);
  sort_part(xyz, codes, copy_order, keys.begin(), split, scratch);
  sort_part(xyz, codes, copy_order, split, keys.end(), scratch);
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = keys[k].index;
  return order;
}

}  // namespace sspc::engine
