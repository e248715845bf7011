#pragma once
// Sampling density of a cloud, measured on a deterministic subset of points.
// The codec derives its default radius and its output density from it.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/point_hash_grid.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

struct SpacingEstimate {
  double median_nn_distance = 0;  // to the nearest other point
  // Points per unit surface area, from the k-NN disc of each sampled point
  // (a locally planar surface holds k points in a disc of radius d_k).
  double surface_density = 0;
  // RMS distance of a point's 16 nearest distinct neighbours to their own
  // least-squares plane: the scanner noise, plus curvature at this scale.
  // The median over samples weighed by the square root of the surface
  // area each stands for, so dense spots do not decide it.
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
  // The surface area each residual stands for (1 / density there; 0 where
  // the density is unknown: the median area then).
  std::vector<double> residual_area;

  void append(const SpacingSamples& other);
  SpacingEstimate estimate() const;
};

// The k nearest of xyz's points to a query, sorted by squared distance, as
// PointKdTree::knn_search gives them; returns how many were found.
using NearestSearch =
    std::function<std::size_t(const double* query, std::size_t k, std::uint32_t* indices,
                              double* squared_distances)>;

// `sample_count` points at a fixed stride over the first `candidates`
// points of xyz (all by default), measured against all of them. The stride
// walks the points in their order: a tile's is canonical (canonical_order.
// hpp), the probe's that of its hashes.
SpacingSamples sample_spacing(std::span<const double> xyz, const NearestSearch& nearest,
                              std::size_t sample_count,
                              std::size_t candidates = std::numeric_limits<std::size_t>::max());
SpacingSamples sample_spacing(const PointKdTree& tree, std::size_t sample_count,
                              std::size_t candidates = std::numeric_limits<std::size_t>::max());
// The same samples, measured against the grid's points (xyz, which the grid
// was built from) in fixed pieces run by `run`, sharing one k-d tree for
// the queries the grid does not answer cheaply.
SpacingSamples sample_spacing(std::span<const double> xyz, const PointHashGrid& grid,
                              std::size_t sample_count, std::size_t candidates,
                              const PieceRunner& run);

SpacingEstimate estimate_spacing(const PointKdTree& tree,
                                 std::size_t sample_count = 4096);

// The estimate for a whole cloud from one measured on a share of its
// points, `kept_fraction` of them, drawn without regard to position (a
// hash of their coordinates): a surface holds the fraction of its points,
// so the density is the share's over the fraction and the nearest point is
// nearer by the square root of it. The plane fit residual stays as
// measured; it holds the bending over the share's wider neighbourhoods.
SpacingEstimate whole_from_share(const SpacingEstimate& share, double kept_fraction);

}  // namespace sspc::engine
