#include "engine/geometry/spacing_estimator.hpp"

#include "engine/geometry/local_frame.hpp"
#include "engine/geometry/nearest_points.hpp"
#include "error/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>


namespace sspc::engine {

namespace {
constexpr std::size_t kDensityNeighbors = 16;
// Neighbours asked for beyond those measured: a point written twice (or a
// sensor's repeated return) takes one position however often it occurs,
// and these leave room for such copies.
constexpr std::size_t kCopyRoom = 16;

double median_of(std::vector<double>& values) {
  if (values.empty()) return 0;
  auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// The value below which half the total weight lies.
double weighted_median(std::vector<std::pair<double, double>>& value_weight) {
  if (value_weight.empty()) return 0;
  std::sort(value_weight.begin(), value_weight.end());
  double total = 0;
  for (const auto& [value, weight] : value_weight) total += weight;
  double below = 0;
  for (const auto& [value, weight] : value_weight) {
    below += weight;
    if (below >= 0.5 * total) return value;
  }
  return value_weight.back().first;
}

bool same_position(std::span<const double> xyz, std::uint32_t a, std::uint32_t b) {
  return xyz[3 * std::size_t{a}] == xyz[3 * std::size_t{b}] &&
         xyz[3 * std::size_t{a} + 1] == xyz[3 * std::size_t{b} + 1] &&
         xyz[3 * std::size_t{a} + 2] == xyz[3 * std::size_t{b} + 2];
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
  const std::size_t k = std::min(kDensityNeighbors + 1, n);  // the point itself and its neighbours
  const std::size_t plain = k, roomy = std::min(k + kCopyRoom, n);
  // A fixed stride keeps the estimate deterministic and spread over the
  // whole file order (scan lines, scans of a merged set).
  const double stride = static_cast<double>(candidates) / static_cast<double>(samples);
  std::vector<std::uint32_t> indices(roomy), distinct;
  std::vector<double> dist_sq(roomy), distinct_sq;
  out.nn_distance.reserve(last - first);
  out.density.reserve(last - first);
  for (std::size_t s = first; s < last; ++s) {
    const std::size_t i = static_cast<std::size_t>(s * stride);
    // Copies of a position measure nothing: a cluster of them would read as
    // a noiseless, infinitely dense surface. Copies lie at one distance,
    // so each is looked for among those at its own distance only; where
    // the plain neighbourhood holds some, a wider one is asked for, with
    // room for twice as many among the points it adds.
    std::size_t found = 0;
    for (std::size_t asked = plain, round = 0; round < 2; ++round) {
      found = nearest(xyz.data() + 3 * i, asked, indices.data(), dist_sq.data());
      distinct.clear();
      distinct_sq.clear();
      for (std::size_t j = 0; j < found && distinct.size() < k; ++j) {
        bool copy = false;
        for (std::size_t d = distinct.size(); d-- > 0 && distinct_sq[d] == dist_sq[j] && !copy;)
          copy = same_position(xyz, distinct[d], indices[j]);
        if (copy) continue;
        distinct.push_back(indices[j]);
        distinct_sq.push_back(dist_sq[j]);
      }
      if (distinct.size() == found) break;
      asked = std::min(roomy, k + 2 * (found - distinct.size()));
    }
    if (distinct.size() >= 2) out.nn_distance.push_back(std::sqrt(distinct_sq[1]));
    // A small cloud is measured whole; otherwise a neighbourhood drowned in
    // copies is left out rather than measured on a few points.
    const bool whole_cloud = found == n;
    if (distinct.size() < (whole_cloud ? 4 : k)) continue;
    double area = 0;
    if (distinct.size() == k && distinct_sq[k - 1] > 0) {
      const double density = static_cast<double>(k) / (std::numbers::pi * distinct_sq[k - 1]);
      out.density.push_back(density);
      area = 1 / density;
    }
    out.residual.push_back(std::sqrt(principal_axes(xyz, distinct).variances(0)));
    out.residual_area.push_back(area);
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
    // The tree pays once one piece's searches have cost the budget: a
    // share of it for each would build it for a cloud whose grid answers a
    // few pieces slowly, and it costs several grids.
    NearestPoints nearest(grid, tree, NearestPoints::tree_budget(grid));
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
  residual_area.insert(residual_area.end(), other.residual_area.begin(), other.residual_area.end());
}

SpacingEstimate SpacingSamples::estimate() const {
  SpacingEstimate e;
  std::vector<double> v = nn_distance;
  e.median_nn_distance = median_of(v);
  // Points sampled at a stride crowd into the densest parts (a spot a
  // scanner dwelt on, the returns near a spinning sensor), which need not
  // be the noisiest; by the area each stands for, the sparsest parts would
  // decide instead, where 16 neighbours span much more than the noise (the
  // far rings of a spinning sensor: 12 cm on a KITTI frame). Weighing each
  // residual by the square root of its area lies between: a spot holding
  // 60 % of the points on 0.2 % of the surface weighs 4 %. On the shared
  // scans this moved the estimate by 0-5 % (the object scans, lille,
  // lone-star), 33 % (autzen) and from 6.9 mm to 1.9 cm (kitti).
  std::vector<double> areas;
  for (double a : residual_area)
    if (a > 0) areas.push_back(a);
  const double typical_area = areas.empty() ? 1 : median_of(areas);
  std::vector<std::pair<double, double>> weighted(residual.size());
  for (std::size_t i = 0; i < residual.size(); ++i) {
    const double a = i < residual_area.size() && residual_area[i] > 0 ? residual_area[i] : typical_area;
    weighted[i] = {residual[i], std::sqrt(a)};
  }
  e.plane_fit_residual = weighted_median(weighted);
  v = density;
  e.surface_density = median_of(v);
  return e;
}

SpacingEstimate estimate_spacing(const PointKdTree& tree, std::size_t sample_count) {
  return sample_spacing(tree, sample_count).estimate();
}

SpacingEstimate whole_from_share(const SpacingEstimate& share, double kept_fraction) {
  if (!(kept_fraction > 0) || kept_fraction > 1)
    throw Error(ErrorCode::Internal, "spacing estimate: a share of " + std::to_string(kept_fraction) + " of the points");
  SpacingEstimate whole = share;
  whole.surface_density = share.surface_density / kept_fraction;
  whole.median_nn_distance = share.median_nn_distance * std::sqrt(kept_fraction);
  return whole;
}

}  // namespace sspc::engine
