#pragma once
// Sampling density of a cloud, measured on a deterministic subset of points.
// The codec derives its default radius and its output density from it.
#include <cstddef>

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

SpacingEstimate estimate_spacing(const PointKdTree& tree,
                                 std::size_t sample_count = 4096);

}  // namespace sspc::engine
