#pragma once
// Local surface estimates of a cloud: unoriented PCA normals and the typical
// point spacing. Both are what the distortion metrics are defined against, so
// their definitions are fixed (k, tie handling, median convention).
#include <cstddef>
#include <span>
#include <vector>

#include "engine/geometry/kd_tree.hpp"

namespace sspc::engine {

// Neighbourhood size of the reference normals in MPEG pc_error style
// metrics; the query point counts as one of the k.
inline constexpr std::size_t kNormalNeighbours = 16;

// Unit normal of every point of `tree` (3*N doubles, interleaved), the
// eigenvector of the smallest eigenvalue of the covariance of its k nearest
// neighbours. The sign is arbitrary (unoriented) but deterministic. Clouds
// smaller than k use every point. Throws InvalidArgument when k == 0.
std::vector<double> estimate_normals(const PointKdTree& tree,
                                     std::size_t k = kNormalNeighbours);

struct SurfaceEstimates {
  std::vector<double> normals;       // as estimate_normals
  std::vector<double> nn_distances;  // as nearest_neighbour_distances
};

// Both estimates from one k-nearest-neighbour query per point (the second
// neighbour is the nearest other point). Throws InvalidArgument when k < 2
// or the cloud has fewer than 2 points.
SurfaceEstimates estimate_normals_and_spacing(const PointKdTree& tree,
                                              std::size_t k = kNormalNeighbours);

// Distance of every point of `tree` to its nearest other point (0 for exact
// duplicates). Throws InvalidArgument when the cloud has fewer than 2 points.
std::vector<double> nearest_neighbour_distances(const PointKdTree& tree);

// Exact median of `values` (mean of the two middle values for an even
// count); reorders `values`. Throws InvalidArgument when it is empty.
double median_in_place(std::vector<double>& values);

// Median of nearest_neighbour_distances(tree).
double median_nn_spacing(const PointKdTree& tree);

// Conveniences that build the k-d tree over `xyz` (3*N doubles) themselves.
std::vector<double> estimate_normals(std::span<const double> xyz,
                                     std::size_t k = kNormalNeighbours);
double median_nn_spacing(std::span<const double> xyz);

}  // namespace sspc::engine
