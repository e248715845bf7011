#include "engine/geometry/spacing_estimator.hpp"

#include "engine/geometry/local_frame.hpp"
#include "engine/geometry/nearest_points.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>


namespace sspc::engine {

namespace {
constexpr std::size_t kDensityNeighbors = 16;

double median_of(std::vector<double>& values) {
  if (values.empty()) return 0;
  auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}
}  // namespace

double SpacingEstimate::radius_holding(double points) const {
  if (surface_density <= 0) return 0;
  return std::sqrt(points / (std::numbers::pi * surface_density));
}

namespace {

// Samples [first, last) of `samples` at a fixed stride over the first
// `candidates` points.
SpacingSamples sample_range(std::span<const double> xyz, const NearestSearch& nearest, std::size_t samples,
                            std::size_t candidates, std::size_t first, std::size_t last) {
  SpacingSamples out;
  const std::size_t n = xyz.size() / 3;
  const std::size_t k = std::min(kDensityNeighbors + 1, n);
  // A fixed stride keeps the estimate deterministic and spread over the
  // whole file order (scan lines, scans of a merged set).
  const double stride = static_cast<double>(candidates) / static_cast<double>(samples);
  std::vector<std::uint32_t> indices(k);
  std::vector<double> dist_sq(k);
  out.nn_distance.reserve(last - first);
  out.density.reserve(last - first);
  for (std::size_t s = first; s < last; ++s) {
    const std::size_t i = static_cast<std::size_t>(s * stride);
    const std::size_t found = nearest(xyz.data() + 3 * i, k, indices.data(), dist_sq.data());
    // Exact duplicates would give zero spacing: take the first distinct one.
    for (std::size_t j = 1; j < found; ++j)
      if (dist_sq[j] > 0) {
        out.nn_distance.push_back(std::sqrt(dist_sq[j]));
        break;
      }
    if (found == k && dist_sq[k - 1] > 0)
      out.density.push_back(static_cast<double>(k) / (std::numbers::pi * dist_sq[k - 1]));
    if (found >= 4)
      out.residual.push_back(std::sqrt(principal_axes(xyz, {indices.data(), found}).variances(0)));
  }
  return out;
}

// How many of sample_count samples a cloud of n points, `candidates` of
// them eligible, gets.
std::size_t samples_for(std::size_t n, std::size_t sample_count, std::size_t candidates) {
  if (n < 2) return 0;
  return std::min(sample_count, std::min(candidates, n));
}

// Samples per piece when they are measured in parallel.
constexpr std::size_t kSamplePiece = 256;

}  // namespace

SpacingSamples sample_spacing(std::span<const double> xyz, const NearestSearch& nearest,
                              std::size_t sample_count, std::size_t candidates) {
  const std::size_t samples = samples_for(xyz.size() / 3, sample_count, candidates);
  if (samples == 0) return {};
  return sample_range(xyz, nearest, samples, std::min(candidates, xyz.size() / 3), 0, samples);
}

SpacingSamples sample_spacing(std::span<const double> xyz, const PointHashGrid& grid,
                              std::size_t sample_count, std::size_t candidates, const PieceRunner& run) {
  const std::size_t samples = samples_for(xyz.size() / 3, sample_count, candidates);
  if (samples == 0) return {};
  candidates = std::min(candidates, xyz.size() / 3);
  const ItemPieces pieces{samples, kSamplePiece};
  std::vector<SpacingSamples> parts(pieces.count());
  LazyKdTree tree(xyz);
  run_pieces(run, pieces.count(), [&](std::size_t p) {
    // The tree pays once one piece's searches have cost as much as reading
    // every point: a share of that for each would build it for a cloud
    // whose grid answers a few pieces slowly, and it costs several grids.
    NearestPoints nearest(grid, tree, static_cast<double>(grid.size()));
    const NearestSearch search = [&](const double* q, std::size_t k, std::uint32_t* indices, double* d_sq) {
      return nearest.search(q, k, indices, d_sq);
    };
    parts[p] = sample_range(xyz, search, samples, candidates, pieces.begin(p), pieces.end(p));
  });
  SpacingSamples out;
  for (const SpacingSamples& part : parts) out.append(part);
  return out;
}

SpacingSamples sample_spacing(const PointKdTree& tree, std::size_t sample_count,
                              std::size_t candidates) {
  const NearestSearch nearest = [&](const double* q, std::size_t k, std::uint32_t* indices, double* d_sq) {
    return tree.knn_search(q, k, indices, d_sq);
  };
  return sample_spacing(tree.points(), nearest, sample_count, candidates);
}

void SpacingSamples::append(const SpacingSamples& other) {
  nn_distance.insert(nn_distance.end(), other.nn_distance.begin(), other.nn_distance.end());
  density.insert(density.end(), other.density.begin(), other.density.end());
  residual.insert(residual.end(), other.residual.begin(), other.residual.end());
}

SpacingEstimate SpacingSamples::estimate() const {
  SpacingEstimate e;
  std::vector<double> v = nn_distance;
  e.median_nn_distance = median_of(v);
  v = residual;
  e.plane_fit_residual = median_of(v);
  v = density;
  e.surface_density = median_of(v);
  return e;
}

SpacingEstimate estimate_spacing(const PointKdTree& tree, std::size_t sample_count) {
  return sample_spacing(tree, sample_count).estimate();
}

}  // namespace sspc::engine
