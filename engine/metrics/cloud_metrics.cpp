#include "engine/metrics/cloud_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/geometry/kd_tree.hpp"
#include "engine/metrics/normal_estimator.hpp"
#include "engine/metrics/spatial_order.hpp"
#include "error/error.hpp"

namespace sspc::engine {

namespace {

// Squared errors of every point of one cloud against its nearest neighbour
// in the other: point-to-point and point-to-plane.
struct SquaredErrors {
  std::vector<double> d1;
  std::vector<double> d2;
};

void validate_cloud(std::span<const double> xyz, const char* name) {
  if (xyz.empty())
    throw Error(ErrorCode::InvalidArgument, std::string("compare: the ") + name + " cloud is empty");
  if (xyz.size() % 3 != 0)
    throw Error(ErrorCode::InvalidArgument,
                std::string("compare: the ") + name + " cloud has " + std::to_string(xyz.size()) +
                    " coordinates, not a multiple of 3");
  if (xyz.size() / 3 > std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::LimitExceeded,
                std::string("compare: the ") + name + " cloud has " + std::to_string(xyz.size() / 3) +
                    " points, more than the 2^32-1 a k-d tree indexes");
  for (std::size_t i = 0; i < xyz.size(); ++i)
    if (!std::isfinite(xyz[i]))
      throw Error(ErrorCode::InvalidArgument,
                  std::string("compare: the ") + name + " cloud has a non-finite coordinate at point " +
                      std::to_string(i / 3));
}

// The given normals, checked and normalised, in their original order.
std::vector<double> checked_normals(std::span<const float> given, std::size_t points) {
  if (given.size() != 3 * points)
    throw Error(ErrorCode::InvalidArgument,
                "compare: the reference has " + std::to_string(points) + " points but " +
                    std::to_string(given.size()) + " normal components");
  std::vector<double> normals(given.size());
  for (std::size_t i = 0; i < points; ++i) {
    const double x = given[3 * i], y = given[3 * i + 1], z = given[3 * i + 2];
    const double length = std::sqrt(x * x + y * y + z * z);
    if (!std::isfinite(length) || length == 0)
      throw Error(ErrorCode::InvalidArgument,
                  "compare: the reference normal of point " + std::to_string(i) +
                      " is zero or not finite");
    normals[3 * i] = x / length;
    normals[3 * i + 1] = y / length;
    normals[3 * i + 2] = z / length;
  }
  return normals;
}

double largest_bbox_side(std::span<const double> xyz) {
  double lo[3] = {xyz[0], xyz[1], xyz[2]};
  double hi[3] = {xyz[0], xyz[1], xyz[2]};
  for (std::size_t i = 3; i < xyz.size(); i += 3)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], xyz[i + c]);
      hi[c] = std::max(hi[c], xyz[i + c]);
    }
  return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
}

// For every source point, the nearest target point. The error is
// recomputed from the coordinates (not taken from the tree) so it does not
// depend on how the tree accumulates distances. D2 projects it on the normal
// of whichever of the two points belongs to the reference.
SquaredErrors nearest_errors(std::span<const double> source, const PointKdTree& target,
                             std::span<const double> ref_normals, bool source_is_ref) {
  const std::size_t n = source.size() / 3;
  const std::span<const double> target_xyz = target.points();
  SquaredErrors errors{std::vector<double>(n), std::vector<double>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = &source[3 * i];
    std::uint32_t nearest = 0;
    double unused = 0;
    target.knn_search(p, 1, &nearest, &unused);
    const double* q = &target_xyz[3 * static_cast<std::size_t>(nearest)];
    const double ex = q[0] - p[0], ey = q[1] - p[1], ez = q[2] - p[2];
    const double* normal = &ref_normals[3 * (source_is_ref ? i : nearest)];
    const double projected = ex * normal[0] + ey * normal[1] + ez * normal[2];
    errors.d1[i] = ex * ex + ey * ey + ez * ez;
    errors.d2[i] = projected * projected;
  }
  return errors;
}

// Neumaier-compensated, so the mean of half a million squared errors keeps
// full precision whatever their spread.
double mean(const std::vector<double>& values) {
  double sum = 0, compensation = 0;
  for (const double v : values) {
    const double t = sum + v;
    compensation += std::abs(sum) >= std::abs(v) ? (sum - t) + v : (v - t) + sum;
    sum = t;
  }
  return (sum + compensation) / static_cast<double>(values.size());
}

double share_above(const std::vector<double>& squared, double threshold) {
  std::size_t count = 0;
  for (const double s : squared)
    if (std::sqrt(s) > threshold) ++count;
  return static_cast<double>(count) / static_cast<double>(squared.size());
}

// Reorders errors.d1.
DirectionMetrics summarize(SquaredErrors& errors) {
  DirectionMetrics m;
  m.d1_mse = mean(errors.d1);
  m.d2_mse = mean(errors.d2);
  m.d1_rmse = std::sqrt(m.d1_mse);
  m.d2_rmse = std::sqrt(m.d2_mse);
  std::vector<double>& d1 = errors.d1;
  m.hausdorff = std::sqrt(*std::max_element(d1.begin(), d1.end()));
  const std::size_t keep = d1.size() - d1.size() / kTrimmedHausdorffDivisor;
  const auto kth = d1.begin() + static_cast<std::ptrdiff_t>(keep - 1);
  std::nth_element(d1.begin(), kth, d1.end());
  m.hausdorff_trimmed = std::sqrt(*kth);
  return m;
}

double resolve_peak(const MetricsOptions& options, std::span<const double> ref_xyz) {
  if (!options.peak) return largest_bbox_side(ref_xyz);
  const double peak = *options.peak;
  if (!std::isfinite(peak) || peak <= 0)
    throw Error(ErrorCode::InvalidArgument,
                "compare: the PSNR peak must be a finite positive number, got " + std::to_string(peak));
  return peak;
}

void check_threshold(double threshold) {
  if (!std::isfinite(threshold) || threshold < 0)
    throw Error(ErrorCode::InvalidArgument,
                "compare: the threshold must be a finite number >= 0, got " + std::to_string(threshold));
}

// What D2 and the shares measure against: one unit normal per reference
// point (in tree order) and the threshold.
struct ReferenceSurface {
  std::vector<double> normals;
  double threshold = 0;
};

// Without given normals and threshold, normals and spacing share one 16-NN
// query per point.
ReferenceSurface reference_surface(const PointKdTree& tree, std::vector<double> given_normals,
                                   std::optional<double> threshold) {
  if (threshold) check_threshold(*threshold);
  if (!threshold && tree.size() < 2)
    throw Error(ErrorCode::InvalidArgument,
                "compare: the reference cloud has a single point, so it has no spacing to "
                "default the threshold to; give a threshold");
  ReferenceSurface surface;
  if (!given_normals.empty()) {
    surface.normals = std::move(given_normals);
    surface.threshold = threshold ? *threshold : median_nn_spacing(tree);
  } else if (threshold) {
    surface.normals = estimate_normals(tree, kNormalNeighbours);
    surface.threshold = *threshold;
  } else {
    SurfaceEstimates estimates = estimate_normals_and_spacing(tree, kNormalNeighbours);
    surface.normals = std::move(estimates.normals);
    surface.threshold = median_in_place(estimates.nn_distances);
  }
  return surface;
}

}  // namespace

double psnr_db(double mse, double peak) {
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return 10 * std::log10(3 * peak * peak / mse);
}

CloudMetrics compare_clouds(std::span<const double> ref_xyz, std::span<const double> test_xyz,
                            const MetricsOptions& options, std::span<const float> ref_normals) {
  validate_cloud(ref_xyz, "reference");
  validate_cloud(test_xyz, "test");
  CloudMetrics m;
  m.points_ref = ref_xyz.size() / 3;
  m.points_test = test_xyz.size() / 3;
  m.peak = resolve_peak(options, ref_xyz);
  std::vector<double> given_normals;
  if (!ref_normals.empty()) given_normals = checked_normals(ref_normals, m.points_ref);

  // Every value below is a sum, maximum or order statistic over points, so
  // it does not depend on the order the points are visited in.
  const std::vector<std::uint32_t> ref_order = morton_order(ref_xyz);
  const std::vector<double> ref = gather_triples(ref_xyz, ref_order);
  const std::vector<double> test = gather_triples(test_xyz, morton_order(test_xyz));
  if (!given_normals.empty()) given_normals = gather_triples(given_normals, ref_order);
  const PointKdTree ref_tree(ref);
  const PointKdTree test_tree(test);
  const ReferenceSurface surface =
      reference_surface(ref_tree, std::move(given_normals), options.threshold);
  m.threshold = surface.threshold;

  SquaredErrors forward = nearest_errors(ref, test_tree, surface.normals, true);
  m.share_d1_above_threshold = share_above(forward.d1, m.threshold);
  m.share_d2_above_threshold = share_above(forward.d2, m.threshold);
  if (options.keep_ref_distances) {
    m.ref_distances.resize(m.points_ref);
    for (std::size_t k = 0; k < m.points_ref; ++k) m.ref_distances[ref_order[k]] = std::sqrt(forward.d1[k]);
  }
  m.ref_to_test = summarize(forward);
  SquaredErrors backward = nearest_errors(test, ref_tree, surface.normals, false);
  m.test_to_ref = summarize(backward);

  m.d1_mse = std::max(m.ref_to_test.d1_mse, m.test_to_ref.d1_mse);
  m.d2_mse = std::max(m.ref_to_test.d2_mse, m.test_to_ref.d2_mse);
  m.d1_rmse = std::sqrt(m.d1_mse);
  m.d2_rmse = std::sqrt(m.d2_mse);
  m.d1_psnr = psnr_db(m.d1_mse, m.peak);
  m.d2_psnr = psnr_db(m.d2_mse, m.peak);
  m.hausdorff = std::max(m.ref_to_test.hausdorff, m.test_to_ref.hausdorff);
  m.hausdorff_trimmed = std::max(m.ref_to_test.hausdorff_trimmed, m.test_to_ref.hausdorff_trimmed);
  return m;
}

}  // namespace sspc::engine
