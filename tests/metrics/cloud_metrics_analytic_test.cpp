// compare_clouds on cases whose answer is known in closed form, and its
// rejection of unusable input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "engine/metrics/cloud_metrics.hpp"
#include "error/error.hpp"
#include "tests/metrics/test_clouds.hpp"
#include "tests/error_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::CloudMetrics;
using sspc::engine::compare_clouds;
using sspc::engine::MetricsOptions;

using sspc::test::require_error;

constexpr double kStep = 0.25;  // exact in binary: grid distances are exact

}  // namespace

TEST_CASE("identical clouds have zero distortion and infinite PSNR", "[metrics][analytic]") {
  sspc::test::SplitMix64 rng(1);
  const std::vector<double> cloud = sspc::test::wavy_surface(3000, 5.0, 1.0, 0.01, rng);
  const CloudMetrics m = compare_clouds(cloud, cloud);
  for (const double v : {m.d1_mse, m.d2_mse, m.d1_rmse, m.d2_rmse, m.hausdorff, m.hausdorff_trimmed,
                         m.ref_to_test.d1_rmse, m.ref_to_test.d2_rmse, m.test_to_ref.d1_rmse,
                         m.test_to_ref.d2_rmse, m.share_d1_above_threshold,
                         m.share_d2_above_threshold})
    REQUIRE(v == 0.0);
  REQUIRE(m.d1_psnr == std::numeric_limits<double>::infinity());
  REQUIRE(m.d2_psnr == std::numeric_limits<double>::infinity());
  REQUIRE(m.points_ref == 3000);
  REQUIRE(m.points_test == 3000);
  REQUIRE(m.threshold > 0);
}

TEST_CASE("a plane shifted along its normal has D1 = D2 = shift", "[metrics][analytic]") {
  const std::vector<double> ref = sspc::test::plane_grid(60, 40, kStep);
  const double t = 0.1;
  const std::vector<double> test = sspc::test::translated(ref, 0, 0, t);
  const CloudMetrics m = compare_clouds(ref, test);
  for (const auto* d : {&m.ref_to_test, &m.test_to_ref}) {
    REQUIRE(d->d1_rmse == Approx(t).epsilon(1e-14));
    REQUIRE(d->d2_rmse == Approx(t).epsilon(1e-12));
    REQUIRE(d->hausdorff == Approx(t).epsilon(1e-14));
    REQUIRE(d->hausdorff_trimmed == Approx(t).epsilon(1e-14));
  }
  REQUIRE(m.d1_rmse == Approx(t).epsilon(1e-14));
  REQUIRE(m.d2_rmse == Approx(t).epsilon(1e-12));
  // Default peak: the largest side of the reference box (59 steps along x).
  REQUIRE(m.peak == 59 * kStep);
  REQUIRE(m.d1_psnr == Approx(10 * std::log10(3 * m.peak * m.peak / (t * t))).epsilon(1e-12));
  REQUIRE(m.d2_psnr == Approx(m.d1_psnr).epsilon(1e-10));
  // Default threshold: the grid step, which the shift stays below.
  REQUIRE(m.threshold == kStep);
  REQUIRE(m.share_d1_above_threshold == 0.0);
  REQUIRE(m.share_d2_above_threshold == 0.0);
}

TEST_CASE("threshold shares count reference points strictly above it", "[metrics][analytic]") {
  const std::vector<double> ref = sspc::test::plane_grid(30, 30, kStep);
  std::vector<double> test = ref;
  // Lift the first 90 points (three rows) by 0.2: above a 0.15 threshold.
  for (std::size_t i = 0; i < 90; ++i) test[3 * i + 2] = 0.2;
  MetricsOptions options;
  options.threshold = 0.15;
  CloudMetrics m = compare_clouds(ref, test, options);
  REQUIRE(m.share_d1_above_threshold == Approx(90.0 / 900.0).epsilon(1e-15));
  REQUIRE(m.share_d2_above_threshold == Approx(90.0 / 900.0).epsilon(1e-15));
  options.threshold = 0.2;  // equal is not above
  m = compare_clouds(ref, test, options);
  REQUIRE(m.share_d1_above_threshold == 0.0);
}

TEST_CASE("an in-plane shift on a dense grid leaves D2 near zero", "[metrics][analytic]") {
  const std::vector<double> ref = sspc::test::plane_grid(50, 50, kStep);
  const double s = 0.1;  // below half a step: each point keeps its partner
  const std::vector<double> test = sspc::test::translated(ref, s, 0, 0);
  const CloudMetrics m = compare_clouds(ref, test);
  REQUIRE(m.d1_rmse == Approx(s).epsilon(1e-12));
  REQUIRE(m.ref_to_test.d1_rmse == Approx(s).epsilon(1e-12));
  REQUIRE(m.test_to_ref.d1_rmse == Approx(s).epsilon(1e-12));
  REQUIRE(m.hausdorff == Approx(s).epsilon(1e-12));
  REQUIRE(m.d2_rmse < 1e-12);
  REQUIRE(m.d2_psnr > m.d1_psnr + 100);
}

TEST_CASE("the PSNR follows the given peak", "[metrics][analytic]") {
  const std::vector<double> ref = sspc::test::plane_grid(20, 20, kStep);
  const std::vector<double> test = sspc::test::translated(ref, 0, 0, 0.05);
  MetricsOptions options;
  options.peak = 10.0;
  const CloudMetrics m = compare_clouds(ref, test, options);
  REQUIRE(m.peak == 10.0);
  REQUIRE(m.d1_psnr == Approx(10 * std::log10(300.0 / (0.05 * 0.05))).epsilon(1e-12));
  REQUIRE(sspc::engine::psnr_db(0.0, 1.0) == std::numeric_limits<double>::infinity());
  REQUIRE(sspc::engine::psnr_db(3.0, 1.0) == 0.0);
}

TEST_CASE("the trimmed Hausdorff distance drops the worst 0.1 % of points", "[metrics][analytic]") {
  const std::vector<double> ref = sspc::test::plane_grid(50, 40, kStep);  // 2000 points
  std::vector<double> test = ref;
  // Two outliers among 2000 test points: both trimmed test->ref
  // (2000 / 1000 = 2); a third survives.
  test[2] = 5.0;
  test[5] = 3.0;
  CloudMetrics m = compare_clouds(ref, test);
  REQUIRE(m.test_to_ref.hausdorff == 5.0);
  REQUIRE(m.test_to_ref.hausdorff_trimmed == 0.0);
  REQUIRE(m.hausdorff == 5.0);
  // ref->test: the two bare reference points are a grid step from the
  // test cloud, and are trimmed as well.
  REQUIRE(m.ref_to_test.hausdorff == kStep);
  REQUIRE(m.ref_to_test.hausdorff_trimmed == 0.0);
  REQUIRE(m.hausdorff_trimmed == 0.0);
  test[8] = 1.0;
  m = compare_clouds(ref, test);
  REQUIRE(m.test_to_ref.hausdorff_trimmed == 1.0);
  REQUIRE(m.hausdorff_trimmed == 1.0);
}

TEST_CASE("given reference normals are used for D2", "[metrics][analytic]") {
  const std::vector<double> ref = sspc::test::plane_grid(20, 20, kStep);
  const std::vector<double> test = sspc::test::translated(ref, 0, 0, 0.1);
  // Normals tilted 60 degrees from z, deliberately unnormalised: the
  // projection of a 0.1 shift along z is 0.1 * cos 60 = 0.05.
  std::vector<float> normals;
  for (std::size_t i = 0; i < ref.size() / 3; ++i)
    normals.insert(normals.end(), {0.0f, 2.0f * std::sqrt(3.0f) / 2.0f, 2.0f * 0.5f});
  const CloudMetrics m = compare_clouds(ref, test, {}, normals);
  REQUIRE(m.d2_rmse == Approx(0.05).epsilon(1e-6));
  REQUIRE(m.d1_rmse == Approx(0.1).epsilon(1e-14));
}

TEST_CASE("compare_clouds rejects unusable input", "[metrics][errors]") {
  const std::vector<double> cloud = sspc::test::plane_grid(4, 4, kStep);
  const std::vector<double> empty;
  require_error([&] { compare_clouds(empty, cloud); }, ErrorCode::InvalidArgument, "reference cloud is empty");
  require_error([&] { compare_clouds(cloud, empty); }, ErrorCode::InvalidArgument, "test cloud is empty");
  require_error([&] { compare_clouds(empty, empty); }, ErrorCode::InvalidArgument, "reference");

  const std::vector<double> ragged(cloud.begin(), cloud.end() - 1);
  require_error([&] { compare_clouds(cloud, ragged); }, ErrorCode::InvalidArgument, "multiple of 3");

  std::vector<double> with_nan = cloud;
  with_nan[3 * 5 + 1] = std::numeric_limits<double>::quiet_NaN();
  require_error([&] { compare_clouds(with_nan, cloud); }, ErrorCode::InvalidArgument,
                "reference cloud has a non-finite coordinate at point 5");
  std::vector<double> with_inf = cloud;
  with_inf[0] = std::numeric_limits<double>::infinity();
  require_error([&] { compare_clouds(cloud, with_inf); }, ErrorCode::InvalidArgument,
                "test cloud has a non-finite coordinate at point 0");

  MetricsOptions bad_peak;
  bad_peak.peak = 0.0;
  require_error([&] { compare_clouds(cloud, cloud, bad_peak); }, ErrorCode::InvalidArgument, "peak");
  bad_peak.peak = std::numeric_limits<double>::infinity();
  require_error([&] { compare_clouds(cloud, cloud, bad_peak); }, ErrorCode::InvalidArgument, "peak");
  MetricsOptions bad_threshold;
  bad_threshold.threshold = -1.0;
  require_error([&] { compare_clouds(cloud, cloud, bad_threshold); }, ErrorCode::InvalidArgument,
                "threshold");

  const std::vector<float> short_normals(3 * 15, 1.0f);
  require_error([&] { compare_clouds(cloud, cloud, {}, short_normals); }, ErrorCode::InvalidArgument,
                "16 points but 45 normal components");
  std::vector<float> zero_normal(3 * 16, 1.0f);
  zero_normal[3 * 9] = zero_normal[3 * 9 + 1] = zero_normal[3 * 9 + 2] = 0.0f;
  require_error([&] { compare_clouds(cloud, cloud, {}, zero_normal); }, ErrorCode::InvalidArgument,
                "normal of point 9");
}

TEST_CASE("a single-point reference needs an explicit threshold", "[metrics][errors]") {
  const std::vector<double> one = {1.0, 2.0, 3.0};
  const std::vector<double> two = {1.0, 2.0, 3.5, 1.0, 2.0, 2.0};
  require_error([&] { compare_clouds(one, two); }, ErrorCode::InvalidArgument, "give a threshold");
  MetricsOptions options;
  options.threshold = 0.75;
  options.peak = 1.0;
  const CloudMetrics m = compare_clouds(one, two, options);
  REQUIRE(m.ref_to_test.d1_rmse == 0.5);
  REQUIRE(m.test_to_ref.d1_rmse == Approx(std::sqrt((0.25 + 1.0) / 2)).epsilon(1e-15));
  REQUIRE(m.hausdorff == 1.0);
  REQUIRE(m.share_d1_above_threshold == 0.0);
}

TEST_CASE("kept reference distances are each point's own, in the order given", "[metrics][analytic]") {
  sspc::test::SplitMix64 rng(42);
  std::vector<double> ref, test;
  for (int i = 0; i < 500; ++i) ref.insert(ref.end(), {rng.uniform(), rng.uniform(), rng.uniform()});
  for (int i = 0; i < 300; ++i) test.insert(test.end(), {rng.uniform(), rng.uniform(), rng.uniform()});
  MetricsOptions options;
  CHECK(compare_clouds(ref, test, options).ref_distances.empty());
  options.keep_ref_distances = true;
  const CloudMetrics m = compare_clouds(ref, test, options);
  REQUIRE(m.ref_distances.size() == 500);
  double largest = 0;
  for (std::size_t a = 0; a < 500; ++a) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < 300; ++b) {
      const double dx = ref[3 * a] - test[3 * b], dy = ref[3 * a + 1] - test[3 * b + 1],
                   dz = ref[3 * a + 2] - test[3 * b + 2];
      best = std::min(best, dx * dx + dy * dy + dz * dz);
    }
    REQUIRE(m.ref_distances[a] == Approx(std::sqrt(best)).epsilon(1e-12));
    largest = std::max(largest, std::sqrt(best));
  }
  CHECK(m.ref_to_test.hausdorff == Approx(largest).epsilon(1e-12));
}
