#include "engine/codec/normal_predictor.hpp"

#include <algorithm>
#include <cstdlib>
#include <unordered_map>

#include "engine/codec/cell_bucket_key.hpp"

namespace sspc::engine {

namespace {

using Vec3 = std::array<std::int64_t, 3>;
// A GCC and Clang extension, which -Wpedantic names unless marked so.
__extension__ typedef __int128 Wide;

// The covariance's smallest-eigenvalue direction is the dominant direction
// of its adjugate (eigenvalues l2 l3, l1 l3, l1 l2): take the adjugate's
// longest column. Returns a zero vector for a degenerate set.
Vec3 plane_normal(const std::vector<Vec3>& offsets) {
  const std::int64_t n = static_cast<std::int64_t>(offsets.size());
  std::int64_t s[3] = {0, 0, 0}, ss[3][3] = {};
  for (const Vec3& d : offsets)
    for (int a = 0; a < 3; ++a) {
      s[a] += d[a];
      for (int b = 0; b < 3; ++b) ss[a][b] += d[a] * d[b];
    }
  std::int64_t c[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) c[a][b] = n * ss[a][b] - s[a] * s[b];
  auto minor = [&](int r0, int r1, int c0, int c1) {
    return Wide{c[r0][c0]} * c[r1][c1] - Wide{c[r0][c1]} * c[r1][c0];
  };
  const Wide adj[3][3] = {{minor(1, 2, 1, 2), -minor(0, 2, 1, 2), minor(0, 1, 1, 2)},
                          {-minor(1, 2, 0, 2), minor(0, 2, 0, 2), -minor(0, 1, 0, 2)},
                          {minor(1, 2, 0, 1), -minor(0, 2, 0, 1), minor(0, 1, 0, 1)}};
  // Exact in 128 bits: offsets are at most `reach` apart and seeds are
  // more than R apart, so the minors stay far below 2^63 and their squares
  // below 2^127. The first column of largest norm wins.
  int best = -1;
  Wide best_norm = 0;
  for (int col = 0; col < 3; ++col) {
    const Wide norm = adj[0][col] * adj[0][col] + adj[1][col] * adj[1][col] + adj[2][col] * adj[2][col];
    if (norm > best_norm) {
      best_norm = norm;
      best = col;
    }
  }
  if (best < 0) return {0, 0, 0};
  // Scale down to int64 exactly enough for the cell arithmetic below.
  Wide v[3] = {adj[0][best], adj[1][best], adj[2][best]};
  Wide largest = 0;
  for (const Wide& x : v) largest = std::max(largest, x < 0 ? -x : x);
  int shift = 0;
  while ((largest >> shift) > (Wide{1} << 40)) ++shift;
  return {static_cast<std::int64_t>(v[0] >> shift), static_cast<std::int64_t>(v[1] >> shift),
          static_cast<std::int64_t>(v[2] >> shift)};
}

// The hemi-octahedral cell of an integer direction, as FrameQuantizer maps
// real ones, in integer arithmetic.
std::optional<NormalCell> cell_of(Vec3 v, int normal_bits) {
  if (v[2] < 0 || (v[2] == 0 && (v[1] < 0 || (v[1] == 0 && v[0] < 0))))
    for (auto& x : v) x = -x;
  const std::int64_t l1 = std::llabs(v[0]) + std::llabs(v[1]) + std::llabs(v[2]);
  if (l1 == 0) return std::nullopt;
  const std::int64_t cells = std::int64_t{1} << normal_bits;
  auto cell = [&](std::int64_t numerator) {  // floor((num / l1 + 1) / 2 * cells)
    const Wide q = (Wide{numerator} + l1) * cells;
    const std::int64_t i = static_cast<std::int64_t>(q / (2 * Wide{l1}));
    return static_cast<std::uint16_t>(std::clamp<std::int64_t>(i, 0, cells - 1));
  };
  return NormalCell{cell(v[0] + v[1]), cell(v[0] - v[1])};
}

}  // namespace

std::vector<std::optional<NormalCell>> predict_normal_cells(std::span<const SeedRecord> records,
                                                            int reach, int normal_bits) {
  const std::int64_t bucket = std::max(1, reach);
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> buckets;
  auto bucket_of = [&](const SeedCell& c, int a) { return c[a] / bucket; };
  for (std::uint32_t i = 0; i < records.size(); ++i) {
    const SeedCell& c = records[i].cell;
    buckets[cell_bucket_key(bucket_of(c, 0), bucket_of(c, 1), bucket_of(c, 2))].push_back(i);
  }
  const std::int64_t reach_sq = std::int64_t{reach} * reach;
  std::vector<std::optional<NormalCell>> out(records.size());
  std::vector<Vec3> offsets;
  for (std::uint32_t i = 0; i < records.size(); ++i) {
    const SeedCell& c = records[i].cell;
    offsets.clear();
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = buckets.find(cell_bucket_key(bucket_of(c, 0) + dx, bucket_of(c, 1) + dy, bucket_of(c, 2) + dz));
          if (it == buckets.end()) continue;
          for (std::uint32_t j : it->second) {
            const Vec3 d{std::int64_t{records[j].cell[0]} - c[0], std::int64_t{records[j].cell[1]} - c[1],
                         std::int64_t{records[j].cell[2]} - c[2]};
            if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= reach_sq) offsets.push_back(d);
          }
        }
    if (offsets.size() >= 4) out[i] = cell_of(plane_normal(offsets), normal_bits);  // self + 3
  }
  return out;
}

}  // namespace sspc::engine
