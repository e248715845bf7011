#include "engine/codec/patch_extractor.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "engine/geometry/morton.hpp"
#include "engine/geometry/seed_selector.hpp"
#include "error/error.hpp"

namespace sspc::engine {

std::uint64_t morton_code(const SeedCell& c) {
  return morton_encode(static_cast<std::uint32_t>(c[0]), static_cast<std::uint32_t>(c[1]),
                       static_cast<std::uint32_t>(c[2]));
}

Eigen::Vector3d seed_position(const SeedCell& cell, double step,
                              const Eigen::Vector3d& origin) {
  return origin + step * Eigen::Vector3d(cell[0], cell[1], cell[2]);
}

PatchExtractor::PatchExtractor(std::span<const double> xyz, const PointHashGrid& grid,
                               std::span<const float> normals,
                               const CodecParameters& params,
                               const std::array<double, 3>& origin)
    : xyz_(xyz),
      normals_(normals),
      params_(params),
      origin_(origin[0], origin[1], origin[2]),
      grid_(grid),
      radial_(params.bins, params.radius),
      quantizer_(params.normal_bits, params.angle_bits),
      builder_(radial_) {}

std::vector<SeedCell> PatchExtractor::select_seeds(std::size_t candidates) {
  const SeedSelection selection =
      SeedSelector(params_.radius, params_.min_neighbors).select(xyz_, grid_, candidates);
  uncovered_ = selection.uncovered;
  constexpr double kMaxCell = kMortonMaxCell;
  std::vector<SeedCell> cells;
  cells.reserve(selection.seeds.size());
  for (std::uint32_t i : selection.seeds) {
    SeedCell c;
    for (int a = 0; a < 3; ++a) {
      const double q = std::round((xyz_[3 * std::size_t{i} + a] - origin_[a]) / params_.seed_step);
      if (!(q >= 0 && q <= kMaxCell))
        throw Error(ErrorCode::LimitExceeded,
                    "tile extent is over 2^21 seed steps; use a larger --radius or smaller tiles");
      c[a] = static_cast<std::int32_t>(q);
    }
    cells.push_back(c);
  }
  std::sort(cells.begin(), cells.end(), [](const SeedCell& a, const SeedCell& b) {
    return morton_code(a) < morton_code(b);
  });
  return cells;
}

LocalFrame PatchExtractor::frame_for(const Eigen::Vector3d& centre,
                                     std::span<const std::uint32_t> neighbors,
                                     FrameCode& code) const {
  const PrincipalAxes axes = principal_axes(xyz_, neighbors);
  Eigen::Vector3d normal = axes.normal;
  if (!normals_.empty()) {
    // Given normals are averaged instead of estimated; t1 still from PCA.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::uint32_t i : neighbors) {
      Eigen::Vector3d ni(normals_[3 * std::size_t{i}], normals_[3 * std::size_t{i} + 1],
                         normals_[3 * std::size_t{i} + 2]);
      sum += ni;
    }
    if (sum.norm() > 1e-9) normal = sum.normalized();
  }
  code = quantizer_.quantize(normal, axes.major);
  LocalFrame frame = quantizer_.decode(code);
  frame.origin = centre;
  return frame;
}

SeedPatch PatchExtractor::build(const SeedCell& cell, Scratch& scratch) const {
  SeedPatch patch;
  patch.cell = cell;
  const Eigen::Vector3d centre = seed_position(cell, params_.seed_step, origin_);
  std::vector<std::uint32_t>& neighbors = scratch.neighbors;
  neighbors.clear();
  grid_.for_each_within(centre.data(), params_.radius, [&](std::uint32_t j) { neighbors.push_back(j); });
  std::sort(neighbors.begin(), neighbors.end());  // order-independent sums
  patch.frame = frame_for(centre, neighbors, patch.frame_code);
  std::vector<Eigen::Vector3d>& local = scratch.local;
  local.resize(neighbors.size());
  for (std::size_t k = 0; k < neighbors.size(); ++k)
    local[k] = patch.frame.to_local(Eigen::Vector3d(&xyz_[3 * std::size_t{neighbors[k]}]));
  builder_.build(local, patch.samples, scratch.heights);
  return patch;
}

}  // namespace sspc::engine
