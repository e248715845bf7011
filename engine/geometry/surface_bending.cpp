#include "engine/geometry/surface_bending.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/geometry/local_frame.hpp"

namespace sspc::engine {

namespace {
// A plane through fewer points says little about bending.
constexpr std::size_t kFewestNeighbours = 8;
// Enough of a disc's points to fit its plane: a patch holds about
// bins^2 = 256 of them, and a stride over more gives the same fit.
constexpr std::size_t kMostNeighbours = 512;
constexpr std::size_t kSamplePiece = 64;

double bending_at(std::span<const double> xyz, const PointHashGrid& grid, std::size_t i, double radius,
                  double noise, std::vector<std::uint32_t>& within, std::vector<std::uint32_t>& fitted) {
  within.clear();
  grid.for_each_within(&xyz[3 * i], radius, [&](std::uint32_t j) { within.push_back(j); });
  if (within.size() < kFewestNeighbours) return -1;
  // A stride over the whole disc, not its nearest points: the bending is
  // that of the radius asked.
  std::sort(within.begin(), within.end());
  const std::size_t kept = std::min(within.size(), kMostNeighbours);
  fitted.resize(kept);
  for (std::size_t j = 0; j < kept; ++j) fitted[j] = within[j * within.size() / kept];
  const PrincipalAxes axes = principal_axes(xyz, fitted);
  const double excess = std::max(0.0, axes.variances(0) - noise * noise);
  return std::sqrt(excess) / radius;
}
}  // namespace

double bending_quantile(std::span<const double> xyz, const PointHashGrid& grid, double radius, double noise,
                        double quantile, std::size_t sample_count, std::size_t candidates,
                        const PieceRunner& run) {
  candidates = std::min(candidates, xyz.size() / 3);
  const std::size_t samples = std::min(sample_count, candidates);
  if (samples == 0 || !(radius > 0)) return 0;
  const double stride = static_cast<double>(candidates) / static_cast<double>(samples);
  const ItemPieces pieces{samples, kSamplePiece};
  std::vector<std::vector<double>> parts(pieces.count());
  run_pieces(run, pieces.count(), [&](std::size_t p) {
    std::vector<std::uint32_t> within, fitted;
    for (std::size_t s = pieces.begin(p); s < pieces.end(p); ++s) {
      const double b = bending_at(xyz, grid, static_cast<std::size_t>(s * stride), radius, noise, within, fitted);
      if (b >= 0) parts[p].push_back(b);
    }
  });
  std::vector<double> all;
  for (const auto& part : parts) all.insert(all.end(), part.begin(), part.end());
  if (all.empty()) return 0;
  const double rank = std::clamp(quantile, 0.0, 1.0) * static_cast<double>(all.size() - 1);
  const auto at = all.begin() + static_cast<std::ptrdiff_t>(rank + 0.5);
  std::nth_element(all.begin(), at, all.end());
  return *at;
}

}  // namespace sspc::engine
