#include "engine/codec/lattice_thinning.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

namespace sspc::engine {

namespace {

constexpr double kMaxExactCell = 4503599627370496.0;  // 2^52
constexpr int kKeyBits = 21;                           // per axis in a packed key

using CellIndex = std::array<std::int64_t, 3>;

struct Candidate {
  std::uint64_t key;  // the cell, packed when the cells fit, else 0
  double centre_distance_sq;
  std::uint32_t point;
};

// Sorts the candidates cell by cell, nearest the centre first (ties: the
// earlier point), and returns the first of every cell. `same_cell` and
// `cell_less` say how cells compare. For cells too far apart to pack.
template <class Less, class Same>
std::vector<std::uint32_t> first_of_each_cell(std::vector<Candidate>& c, Less cell_less, Same same_cell) {
  std::sort(c.begin(), c.end(), [&](const Candidate& a, const Candidate& b) {
    if (cell_less(a, b)) return true;
    if (cell_less(b, a)) return false;
    if (a.centre_distance_sq != b.centre_distance_sq) return a.centre_distance_sq < b.centre_distance_sq;
    return a.point < b.point;
  });
  std::vector<std::uint32_t> kept;
  for (std::size_t k = 0; k < c.size(); ++k)
    if (k == 0 || !same_cell(c[k - 1], c[k])) kept.push_back(c[k].point);
  return kept;
}

// The same choice through a hash table of packed cell keys, in one pass
// (points in order, so a tie keeps the earlier): no sort of every point.
std::vector<std::uint32_t> first_of_each_key(const std::vector<Candidate>& c) {
  constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  const std::size_t mask = std::bit_ceil(2 * c.size()) - 1;
  std::vector<std::uint64_t> keys(mask + 1, kEmpty);
  std::vector<std::uint32_t> best(mask + 1);
  for (std::uint32_t i = 0; i < c.size(); ++i) {
    std::size_t at = static_cast<std::size_t>((c[i].key * 0x9E3779B97F4A7C15u) >> 20) & mask;
    while (keys[at] != kEmpty && keys[at] != c[i].key) at = (at + 1) & mask;
    if (keys[at] == kEmpty) {
      keys[at] = c[i].key;
      best[at] = i;
    } else if (c[i].centre_distance_sq < c[best[at]].centre_distance_sq) {
      best[at] = i;
    }
  }
  std::vector<std::uint32_t> kept;
  for (std::size_t at = 0; at <= mask; ++at)
    if (keys[at] != kEmpty) kept.push_back(c[best[at]].point);
  return kept;
}

}  // namespace

void thin_on_lattice(std::vector<double>& xyz, std::size_t first, double step) {
  const std::size_t begin = first, count = xyz.size() / 3 - begin;
  if (count < 2) return;
  std::vector<CellIndex> cells(count);
  std::vector<Candidate> candidates(count);
  CellIndex lo{}, hi{};
  for (std::size_t i = 0; i < count; ++i) {
    const double* p = &xyz[3 * (begin + i)];
    double d_sq = 0;
    for (int a = 0; a < 3; ++a) {
      const double c = std::floor(p[a] / step);
      if (!(std::abs(c) < kMaxExactCell)) return;
      cells[i][a] = static_cast<std::int64_t>(c);
      const double d = p[a] - (c + 0.5) * step;
      d_sq += d * d;
      lo[a] = i == 0 ? cells[i][a] : std::min(lo[a], cells[i][a]);
      hi[a] = i == 0 ? cells[i][a] : std::max(hi[a], cells[i][a]);
    }
    candidates[i] = {0, d_sq, static_cast<std::uint32_t>(i)};
  }
  bool packable = true;
  for (int a = 0; a < 3; ++a) packable = packable && hi[a] - lo[a] < (std::int64_t{1} << kKeyBits);
  std::vector<std::uint32_t> kept;
  if (packable) {  // one integer compare per pair: most tiles
    for (Candidate& c : candidates) {
      const CellIndex& k = cells[c.point];
      c.key = static_cast<std::uint64_t>(k[0] - lo[0]) | static_cast<std::uint64_t>(k[1] - lo[1]) << kKeyBits |
              static_cast<std::uint64_t>(k[2] - lo[2]) << (2 * kKeyBits);
    }
    kept = first_of_each_key(candidates);
  } else {
    kept = first_of_each_cell(
        candidates, [&](const Candidate& a, const Candidate& b) { return cells[a.point] < cells[b.point]; },
        [&](const Candidate& a, const Candidate& b) { return cells[a.point] == cells[b.point]; });
  }
  std::sort(kept.begin(), kept.end());  // back in their decoded order
  std::size_t out = 3 * begin;
  for (const std::uint32_t i : kept) {
    for (int a = 0; a < 3; ++a) xyz[out + a] = xyz[3 * (begin + i) + a];
    out += 3;
  }
  xyz.resize(out);
}

void thin_in_order(std::vector<double>& xyz, std::size_t first, double fraction) {
  const std::size_t count = xyz.size() / 3;
  if (first >= count || !(fraction < 1)) return;
  const double f = std::max(fraction, 0.0);
  std::size_t kept = first;
  for (std::size_t k = 0; k < count - first; ++k) {
    const double at = static_cast<double>(k);
    if (std::floor((at + 0.5) * f) == std::floor((at - 0.5) * f)) continue;
    for (int a = 0; a < 3; ++a) xyz[3 * kept + a] = xyz[3 * (first + k) + a];
    ++kept;
  }
  xyz.resize(3 * kept);
}

}  // namespace sspc::engine
