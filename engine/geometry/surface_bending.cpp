#include "engine/geometry/surface_bending.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/geometry/local_frame.hpp"
#include "engine/geometry/strided_samples.hpp"

namespace sspc::engine {

namespace {
// A plane through fewer points says little about bending.
constexpr std::size_t kFewestNeighbours = 8;
// Enough of a disc's points to fit its plane: a patch holds about
// bins^2 = 256 of them, and a stride over more gives the same fit.
constexpr std::size_t kMostNeighbours = 512;
constexpr std::size_t kSamplePiece = 64;

struct Scratch {
  std::vector<std::uint32_t> within, fitted;
};

double bending_at(std::span<const double> xyz, const PointHashGrid& grid, std::size_t i, double radius,
                  double noise, Scratch& s) {
  s.within.clear();
  grid.gather_within(&xyz[3 * i], radius, s.within);
  if (s.within.size() < kFewestNeighbours) return -1;
  // A stride over the whole disc, not its nearest points: the bending is
  // that of the radius asked.
  keep_at_stride(s.within, kMostNeighbours, s.fitted);
  const PrincipalAxes axes = principal_axes(xyz, s.fitted);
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
  return quantile_of(measure_at_stride<Scratch>(samples, candidates, kSamplePiece, run,
                                                 [&](std::size_t i, Scratch& scratch) {
                                                   return bending_at(xyz, grid, i, radius, noise, scratch);
                                                 }),
                     quantile);
}

}  // namespace sspc::engine
