// Every value of compare_clouds against an O(n^2) brute-force evaluation of
// the same definitions.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "engine/metrics/cloud_metrics.hpp"
#include "tests/metrics/test_clouds.hpp"

namespace {

using sspc::engine::CloudMetrics;
using sspc::engine::DirectionMetrics;
using sspc::engine::MetricsOptions;

double squared_distance(const std::vector<double>& a, std::size_t i, const std::vector<double>& b,
                        std::size_t j) {
  const double dx = b[3 * j] - a[3 * i], dy = b[3 * j + 1] - a[3 * i + 1],
               dz = b[3 * j + 2] - a[3 * i + 2];
  return dx * dx + dy * dy + dz * dz;
}

std::size_t brute_nearest(const std::vector<double>& from, std::size_t i,
                          const std::vector<double>& to) {
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < to.size() / 3; ++j) {
    const double d = squared_distance(from, i, to, j);
    if (d < best_d) {
      best_d = d;
      best = j;
    }
  }
  return best;
}

std::vector<double> brute_normals(const std::vector<double>& xyz, std::size_t k) {
  const std::size_t n = xyz.size() / 3;
  std::vector<double> normals(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::pair<double, std::size_t>> all;
    for (std::size_t j = 0; j < n; ++j) all.emplace_back(squared_distance(xyz, i, xyz, j), j);
    std::sort(all.begin(), all.end());
    const std::size_t kk = std::min(k, n);
    const Eigen::Vector3d origin(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t m = 0; m < kk; ++m) {
      const std::size_t j = all[m].second;
      mean += Eigen::Vector3d(xyz[3 * j], xyz[3 * j + 1], xyz[3 * j + 2]) - origin;
    }
    mean /= static_cast<double>(kk);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t m = 0; m < kk; ++m) {
      const std::size_t j = all[m].second;
      const Eigen::Vector3d d = Eigen::Vector3d(xyz[3 * j], xyz[3 * j + 1], xyz[3 * j + 2]) - origin - mean;
      cov += d * d.transpose();
    }
    const Eigen::Vector3d v = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
    for (int c = 0; c < 3; ++c) normals[3 * i + c] = v[c] / v.norm();
  }
  return normals;
}

double brute_median_spacing(const std::vector<double>& xyz) {
  const std::size_t n = xyz.size() / 3;
  std::vector<double> spacing;
  for (std::size_t i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) best = std::min(best, std::sqrt(squared_distance(xyz, i, xyz, j)));
    spacing.push_back(best);
  }
  std::sort(spacing.begin(), spacing.end());
  return n % 2 ? spacing[n / 2] : (spacing[n / 2 - 1] + spacing[n / 2]) / 2;
}

struct BruteDirection {
  DirectionMetrics metrics;
  std::vector<double> d1;  // per point, not squared
  std::vector<double> d2;  // per point, absolute
};

BruteDirection brute_direction(const std::vector<double>& from, const std::vector<double>& to,
                               const std::vector<double>& ref_normals, bool from_is_ref) {
  BruteDirection out;
  const std::size_t n = from.size() / 3;
  double sum1 = 0, sum2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = brute_nearest(from, i, to);
    const std::size_t r = from_is_ref ? i : j;
    double projected = 0;
    for (int c = 0; c < 3; ++c) projected += (to[3 * j + c] - from[3 * i + c]) * ref_normals[3 * r + c];
    const double d1_sq = squared_distance(from, i, to, j);
    sum1 += d1_sq;
    sum2 += projected * projected;
    out.d1.push_back(std::sqrt(d1_sq));
    out.d2.push_back(std::abs(projected));
  }
  out.metrics.d1_mse = sum1 / n;
  out.metrics.d2_mse = sum2 / n;
  out.metrics.d1_rmse = std::sqrt(out.metrics.d1_mse);
  out.metrics.d2_rmse = std::sqrt(out.metrics.d2_mse);
  std::vector<double> sorted = out.d1;
  std::sort(sorted.begin(), sorted.end());
  out.metrics.hausdorff = sorted.back();
  out.metrics.hausdorff_trimmed = sorted[n - 1 - n / 1000];
  return out;
}

double share_above(const std::vector<double>& values, double threshold) {
  const auto count = std::count_if(values.begin(), values.end(), [&](double v) { return v > threshold; });
  return static_cast<double>(count) / static_cast<double>(values.size());
}

CloudMetrics brute_compare(const std::vector<double>& ref, const std::vector<double>& test,
                           const MetricsOptions& options, const std::vector<double>& normals) {
  CloudMetrics m;
  m.points_ref = ref.size() / 3;
  m.points_test = test.size() / 3;
  double lo[3], hi[3];
  for (int c = 0; c < 3; ++c) {
    lo[c] = hi[c] = ref[c];
    for (std::size_t i = 0; i < ref.size(); i += 3) {
      lo[c] = std::min(lo[c], ref[i + c]);
      hi[c] = std::max(hi[c], ref[i + c]);
    }
  }
  m.peak = options.peak ? *options.peak : std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  m.threshold = options.threshold ? *options.threshold : brute_median_spacing(ref);
  const BruteDirection f = brute_direction(ref, test, normals, true);
  const BruteDirection b = brute_direction(test, ref, normals, false);
  m.ref_to_test = f.metrics;
  m.test_to_ref = b.metrics;
  m.d1_mse = std::max(f.metrics.d1_mse, b.metrics.d1_mse);
  m.d2_mse = std::max(f.metrics.d2_mse, b.metrics.d2_mse);
  m.d1_rmse = std::sqrt(m.d1_mse);
  m.d2_rmse = std::sqrt(m.d2_mse);
  m.d1_psnr = 10 * std::log10(3 * m.peak * m.peak / m.d1_mse);
  m.d2_psnr = 10 * std::log10(3 * m.peak * m.peak / m.d2_mse);
  m.hausdorff = std::max(f.metrics.hausdorff, b.metrics.hausdorff);
  m.hausdorff_trimmed = std::max(f.metrics.hausdorff_trimmed, b.metrics.hausdorff_trimmed);
  m.share_d1_above_threshold = share_above(f.d1, m.threshold);
  m.share_d2_above_threshold = share_above(f.d2, m.threshold);
  return m;
}

void require_close(double actual, double expected, double relative) {
  REQUIRE(actual == Approx(expected).epsilon(relative).margin(1e-300));
}

void require_same_direction(const DirectionMetrics& a, const DirectionMetrics& e, double rel) {
  require_close(a.d1_mse, e.d1_mse, 1e-12);
  require_close(a.d1_rmse, e.d1_rmse, 1e-12);
  require_close(a.d2_mse, e.d2_mse, rel);
  require_close(a.d2_rmse, e.d2_rmse, rel);
  REQUIRE(a.hausdorff == e.hausdorff);
  REQUIRE(a.hausdorff_trimmed == e.hausdorff_trimmed);
}

// D1 values and distances are exact (same nearest point, same arithmetic);
// D2 goes through an eigen-solver, so it gets `d2_rel`.
void require_same(const CloudMetrics& a, const CloudMetrics& e, double d2_rel) {
  REQUIRE(a.points_ref == e.points_ref);
  REQUIRE(a.points_test == e.points_test);
  REQUIRE(a.peak == e.peak);
  require_close(a.threshold, e.threshold, 1e-15);
  {
    INFO("ref -> test");
    require_same_direction(a.ref_to_test, e.ref_to_test, d2_rel);
  }
  {
    INFO("test -> ref");
    require_same_direction(a.test_to_ref, e.test_to_ref, d2_rel);
  }
  require_close(a.d1_mse, e.d1_mse, 1e-12);
  require_close(a.d2_mse, e.d2_mse, d2_rel);
  require_close(a.d1_rmse, e.d1_rmse, 1e-12);
  require_close(a.d2_rmse, e.d2_rmse, d2_rel);
  require_close(a.d1_psnr, e.d1_psnr, 1e-12);
  require_close(a.d2_psnr, e.d2_psnr, d2_rel);
  REQUIRE(a.hausdorff == e.hausdorff);
  REQUIRE(a.hausdorff_trimmed == e.hausdorff_trimmed);
  REQUIRE(a.share_d1_above_threshold == e.share_d1_above_threshold);
  REQUIRE(a.share_d2_above_threshold == e.share_d2_above_threshold);
}

std::vector<double> as_doubles(const std::vector<float>& v) { return {v.begin(), v.end()}; }

std::vector<double> normalised(std::vector<double> v) {
  for (std::size_t i = 0; i < v.size(); i += 3) {
    const double len = std::sqrt(v[i] * v[i] + v[i + 1] * v[i + 1] + v[i + 2] * v[i + 2]);
    for (int c = 0; c < 3; ++c) v[i + c] /= len;
  }
  return v;
}

}  // namespace

TEST_CASE("compare_clouds matches brute force on a noisy surface with PCA normals",
          "[metrics][oracle]") {
  sspc::test::SplitMix64 rng(7);
  const std::vector<double> ref = sspc::test::wavy_surface(2300, 6.0, 0.8, 0.01, rng);
  // The test cloud: a jittered subset, some fresh surface samples and a few
  // far outliers, so both directions differ and trimming removes something.
  std::vector<double> test = sspc::test::jittered(
      std::vector<double>(ref.begin(), ref.begin() + 3 * 1600), 0.03, rng);
  const std::vector<double> fresh = sspc::test::wavy_surface(450, 6.0, 0.8, 0.02, rng);
  test.insert(test.end(), fresh.begin(), fresh.end());
  for (const double z : {3.0, 4.5, -2.0}) test.insert(test.end(), {3.0, 3.0, z});
  REQUIRE(test.size() / 3 == 2053);

  const CloudMetrics actual = sspc::engine::compare_clouds(ref, test);
  const CloudMetrics expected = brute_compare(ref, test, {}, brute_normals(ref, 16));
  require_same(actual, expected, 1e-9);
  // The worst two test points are dropped from the test->ref trimmed value.
  REQUIRE(actual.test_to_ref.hausdorff_trimmed < actual.test_to_ref.hausdorff);
  REQUIRE(actual.share_d1_above_threshold > 0.1);
  REQUIRE(actual.share_d1_above_threshold < 0.99);
}

TEST_CASE("compare_clouds matches brute force with given normals, peak and threshold",
          "[metrics][oracle]") {
  sspc::test::SplitMix64 rng(11);
  std::vector<double> ref, test;
  std::vector<float> normals;
  for (int i = 0; i < 1200; ++i) {
    for (int c = 0; c < 3; ++c) ref.push_back(rng.uniform(-1, 1));
    for (int c = 0; c < 3; ++c) normals.push_back(static_cast<float>(rng.uniform(0.1, 2.0)));
  }
  for (int i = 0; i < 900; ++i)
    for (int c = 0; c < 3; ++c) test.push_back(rng.uniform(-1.2, 1.2));

  MetricsOptions options;
  options.peak = 2.5;
  options.threshold = 0.07;
  const CloudMetrics actual = sspc::engine::compare_clouds(ref, test, options, normals);
  const CloudMetrics expected = brute_compare(ref, test, options, normalised(as_doubles(normals)));
  require_same(actual, expected, 1e-12);
  REQUIRE(actual.peak == 2.5);
  REQUIRE(actual.threshold == 0.07);
  REQUIRE(actual.share_d2_above_threshold < actual.share_d1_above_threshold);
}

TEST_CASE("compare_clouds matches brute force on clouds smaller than the PCA neighbourhood",
          "[metrics][oracle]") {
  sspc::test::SplitMix64 rng(3);
  const std::vector<double> ref = sspc::test::wavy_surface(7, 2.0, 0.3, 0.0, rng);
  const std::vector<double> test = sspc::test::wavy_surface(4, 2.0, 0.3, 0.05, rng);
  const CloudMetrics actual = sspc::engine::compare_clouds(ref, test);
  require_same(actual, brute_compare(ref, test, {}, brute_normals(ref, 16)), 1e-9);
}
