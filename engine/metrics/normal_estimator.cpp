#include "engine/metrics/normal_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <Eigen/Eigenvalues>

#include "error/error.hpp"

namespace sspc::engine {

namespace {

Eigen::Vector3d point_at(std::span<const double> xyz, std::size_t i) {
  return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
}

// Coordinates are taken relative to the query point before summing, so
// clouds far from the origin (geographic offsets) keep their precision.
Eigen::Vector3d pca_normal(std::span<const double> xyz, const Eigen::Vector3d& origin,
                           const std::uint32_t* indices, std::size_t count) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < count; ++j) mean += point_at(xyz, indices[j]) - origin;
  mean /= static_cast<double>(count);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < count; ++j) {
    const Eigen::Vector3d d = point_at(xyz, indices[j]) - origin - mean;
    covariance.noalias() += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  // Eigenvalues come sorted ascending: column 0 spans the flattest direction.
  return solver.eigenvectors().col(0).normalized();
}

void require_two_points(const PointKdTree& tree) {
  if (tree.size() < 2)
    throw Error(ErrorCode::InvalidArgument,
                "nearest-neighbour spacing: the cloud has " + std::to_string(tree.size()) +
                    " point(s), at least 2 are needed");
}

// One k-NN query per point gives its normal and, when `nn_distances` is
// given, its distance to the nearest other point: with the point itself
// first (distance 0), that is the second hit, 0 for duplicates as it should.
std::vector<double> normals_from_neighbours(const PointKdTree& tree, std::size_t k,
                                            std::vector<double>* nn_distances) {
  const std::span<const double> xyz = tree.points();
  const std::size_t n = tree.size();
  const std::size_t kk = std::min(k, n);
  std::vector<std::uint32_t> indices(kk);
  std::vector<double> squared(kk);
  std::vector<double> normals(3 * n);
  if (nn_distances) nn_distances->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t found = tree.knn_search(&xyz[3 * i], kk, indices.data(), squared.data());
    const Eigen::Vector3d normal = pca_normal(xyz, point_at(xyz, i), indices.data(), found);
    for (int c = 0; c < 3; ++c) normals[3 * i + c] = normal[c];
    if (nn_distances) (*nn_distances)[i] = std::sqrt(squared[1]);
  }
  return normals;
}

}  // namespace

std::vector<double> estimate_normals(const PointKdTree& tree, std::size_t k) {
  if (k == 0)
    throw Error(ErrorCode::InvalidArgument, "normal estimation: neighbourhood size k must be positive");
  return normals_from_neighbours(tree, k, nullptr);
}

SurfaceEstimates estimate_normals_and_spacing(const PointKdTree& tree, std::size_t k) {
  if (k < 2)
    throw Error(ErrorCode::InvalidArgument,
                "normal and spacing estimation: neighbourhood size k must be at least 2, got " +
                    std::to_string(k));
  require_two_points(tree);
  SurfaceEstimates estimates;
  estimates.normals = normals_from_neighbours(tree, k, &estimates.nn_distances);
  return estimates;
}

std::vector<double> nearest_neighbour_distances(const PointKdTree& tree) {
  require_two_points(tree);
  const std::size_t n = tree.size();
  const std::span<const double> xyz = tree.points();
  std::vector<double> distances(n);
  // Second hit = nearest other point, as in normals_from_neighbours.
  std::uint32_t indices[2];
  double squared[2];
  for (std::size_t i = 0; i < n; ++i) {
    tree.knn_search(&xyz[3 * i], 2, indices, squared);
    distances[i] = std::sqrt(squared[1]);
  }
  return distances;
}

double median_in_place(std::vector<double>& values) {
  if (values.empty())
    throw Error(ErrorCode::InvalidArgument, "median of an empty set of values");
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return lower + (upper - lower) / 2;
}

double median_nn_spacing(const PointKdTree& tree) {
  std::vector<double> distances = nearest_neighbour_distances(tree);
  return median_in_place(distances);
}

std::vector<double> estimate_normals(std::span<const double> xyz, std::size_t k) {
  const PointKdTree tree(xyz);
  return estimate_normals(tree, k);
}

double median_nn_spacing(std::span<const double> xyz) {
  const PointKdTree tree(xyz);
  return median_nn_spacing(tree);
}

}  // namespace sspc::engine
