#pragma once
// Sampling density of a cloud, measured on a deterministic subset of points.
// The codec derives its default radius and its output density from it.
#include <cstddef>
#include <limits>
#include <vector>

#include "engine/geometry/kd_tree.hpp"

namespace sspc::engine {

struct SpacingEstimate {
  double median_nn_distance = 0;  // to the nearest other point
  // Points per unit surface area, from the k-NN disc of each sampled point
  // (a locally planar surface holds k points in a disc of radius d_k).
  double surface_density = 0;
  // Median RMS distance of a point's 16 nearest neighbours to their own
  // least-squares plane: the scanner noise, plus curvature at this scale.
  double plane_fit_residual = 0;

  // Radius whose disc holds `points` points at this density.
  double radius_holding(double points) const;
};

// Per-point measurements behind an estimate, so that samples drawn from
// several trees (the tiles of one cloud) pool into the estimate a single
// tree over all of them would give.
struct SpacingSamples {
  std::vector<double> nn_distance;
  std::vector<double> density;   // k / (pi d_k^2) at each sampled point
  std::vector<double> residual;

  void append(const SpacingSamples& other);
  SpacingEstimate estimate() const;
};

// `sample_count` points at a fixed stride over the first `candidates`
// points of the tree (all by default), measured against the whole tree.
SpacingSamples sample_spacing(const PointKdTree& tree, std::size_t sample_count,
                              std::size_t candidates = std::numeric_limits<std::size_t>::max());

SpacingEstimate estimate_spacing(const PointKdTree& tree,
                                 std::size_t sample_count = 4096);

}  // namespace sspc::engine
