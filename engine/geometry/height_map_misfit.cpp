#include "engine/geometry/height_map_misfit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/geometry/height_map_builder.hpp"
#include "engine/geometry/local_frame.hpp"
#include "engine/geometry/radial_grid.hpp"
#include "engine/geometry/strided_samples.hpp"

namespace sspc::engine {

namespace {
// Fewer points than this fit no quadric worth reading.
constexpr std::size_t kFewestNeighbours = 12;
// A stride over a denser disc gives the same map within its noise, at a
// bounded cost per sample.
constexpr std::size_t kMostNeighbours = 4096;
constexpr std::size_t kSamplePiece = 32;

LocalFrame frame_of(const PrincipalAxes& axes, const Eigen::Vector3d& centre) {
  LocalFrame f;
  f.origin = centre;
  f.n = axes.normal.normalized();
  Eigen::Vector3d t1 = axes.major - axes.major.dot(f.n) * f.n;
  if (t1.norm() < 1e-12) t1 = f.n.unitOrthogonal();
  f.t1 = t1.normalized();
  f.t2 = f.n.cross(f.t1);
  return f;
}

struct Scratch {
  std::vector<std::uint32_t> within, fitted;
  std::vector<Eigen::Vector3d> local, held_out;
  PatchSamples samples;
};

double misfit_at(std::span<const double> xyz, const PointHashGrid& grid, const RadialGrid& radial,
                 const HeightMapBuilder& builder, std::size_t i, double noise, Scratch& s) {
  const double radius = radial.radius();
  s.within.clear();
  grid.gather_within(&xyz[3 * i], radius, s.within);
  if (s.within.size() < kFewestNeighbours) return -1;
  keep_at_stride(s.within, kMostNeighbours, s.fitted);
  const std::size_t kept = s.fitted.size();
  const PrincipalAxes axes = principal_axes(xyz, s.fitted);
  if (!axes.valid) return -1;
  const LocalFrame frame = frame_of(axes, Eigen::Vector3d(&xyz[3 * i]));
  // The map of every other point, read at those points and at the rest:
  // on its own points a map follows some of their noise, more where it has
  // fewer points per cell, and between them it adds as much of its own, so
  // the mean of the two squares is the noise plus what the map cannot hold
  // at any density.
  s.local.clear();
  s.held_out.clear();
  for (std::size_t j = 0; j < kept; ++j)
    (j % 2 ? s.held_out : s.local).push_back(frame.to_local(Eigen::Vector3d(&xyz[3 * std::size_t{s.fitted[j]}])));
  builder.build(s.local, s.samples);
  const auto mean_square = [&](const std::vector<Eigen::Vector3d>& points) {
    double sum = 0;
    for (const Eigen::Vector3d& q : points) {
      const double d = q.z() - radial.interpolate(s.samples.heights, q.x(), q.y());
      sum += d * d;
    }
    return sum / static_cast<double>(points.size());
  };
  const double square = 0.5 * (mean_square(s.local) + mean_square(s.held_out));
  const double excess = std::max(0.0, square - noise * noise);
  return std::sqrt(excess);
}
}  // namespace

std::vector<double> height_map_misfits(std::span<const double> xyz, const PointHashGrid& grid, double radius,
                                       int bins, double noise, std::size_t sample_count, std::size_t candidates,
                                       const PieceRunner& run) {
  candidates = std::min(candidates, xyz.size() / 3);
  const std::size_t samples = std::min(sample_count, candidates);
  if (samples == 0 || !(radius > 0)) return {};
  const RadialGrid radial(bins, radius);
  const HeightMapBuilder builder(radial);
  return measure_at_stride<Scratch>(samples, candidates, kSamplePiece, run, [&](std::size_t i, Scratch& scratch) {
    return misfit_at(xyz, grid, radial, builder, i, noise, scratch);
  });
}

}  // namespace sspc::engine
