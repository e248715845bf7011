// PCA normals against known surfaces; nearest-neighbour spacing and median.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "engine/geometry/kd_tree.hpp"
#include "engine/metrics/normal_estimator.hpp"
#include "error/error.hpp"
#include "tests/metrics/test_clouds.hpp"

namespace {

using sspc::engine::PointKdTree;

constexpr double kPi = 3.141592653589793;

// Angle in degrees between the unoriented normal i and `expected` (unit).
double angle_deg(const std::vector<double>& normals, std::size_t i, const double expected[3]) {
  const double dot = normals[3 * i] * expected[0] + normals[3 * i + 1] * expected[1] +
                     normals[3 * i + 2] * expected[2];
  return std::acos(std::min(1.0, std::abs(dot))) * 180.0 / kPi;
}

struct AngleStats {
  double mean = 0;
  double max = 0;
};

template <class Expected>
AngleStats angle_stats(const std::vector<double>& normals, Expected expected_of) {
  AngleStats s;
  const std::size_t n = normals.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    double e[3];
    expected_of(i, e);
    const double a = angle_deg(normals, i, e);
    s.mean += a / static_cast<double>(n);
    s.max = std::max(s.max, a);
  }
  return s;
}

void require_unit(const std::vector<double>& normals) {
  for (std::size_t i = 0; i < normals.size(); i += 3) {
    const double len = std::sqrt(normals[i] * normals[i] + normals[i + 1] * normals[i + 1] +
                                 normals[i + 2] * normals[i + 2]);
    REQUIRE(len == Approx(1.0).epsilon(1e-12));
  }
}

}  // namespace

TEST_CASE("normals of an exact plane are its normal", "[metrics][normals]") {
  const std::vector<double> xyz = sspc::test::plane_grid(20, 15, 0.25);
  const PointKdTree tree(xyz);
  const std::vector<double> normals = sspc::engine::estimate_normals(tree);
  REQUIRE(normals.size() == xyz.size());
  for (std::size_t i = 0; i < normals.size(); i += 3) {
    REQUIRE(std::abs(normals[i + 2]) == Approx(1.0).epsilon(1e-14));
    REQUIRE(std::abs(normals[i]) < 1e-14);
    REQUIRE(std::abs(normals[i + 1]) < 1e-14);
  }
}

TEST_CASE("normals of a noisy tilted plane are within a few degrees", "[metrics][normals]") {
  sspc::test::SplitMix64 rng(21);
  // Orthonormal frame (u, v, n) with n = (1, 2, 2) / 3.
  const double n[3] = {1.0 / 3, 2.0 / 3, 2.0 / 3};
  const double u[3] = {2.0 / 3, 1.0 / 3, -2.0 / 3};
  const double v[3] = {2.0 / 3, -2.0 / 3, 1.0 / 3};
  std::vector<double> xyz;
  for (int i = 0; i < 4000; ++i) {
    const double a = rng.uniform(-5, 5), b = rng.uniform(-5, 5), h = 0.01 * rng.normal();
    for (int c = 0; c < 3; ++c) xyz.push_back(100.0 + a * u[c] + b * v[c] + h * n[c]);
  }
  const PointKdTree tree(xyz);
  const std::vector<double> normals = sspc::engine::estimate_normals(tree);
  require_unit(normals);
  const AngleStats s = angle_stats(normals, [&](std::size_t, double e[3]) {
    for (int c = 0; c < 3; ++c) e[c] = n[c];
  });
  INFO("mean " << s.mean << " max " << s.max);
  REQUIRE(s.mean < 2.0);
  REQUIRE(s.max < 8.0);
}

TEST_CASE("normals of a noisy sphere are radial within a few degrees", "[metrics][normals]") {
  sspc::test::SplitMix64 rng(5);
  // Fibonacci sphere of radius 2 with radial noise.
  const std::size_t count = 6000;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  std::vector<double> xyz;
  for (std::size_t i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / count;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = golden * static_cast<double>(i);
    const double radius = 2.0 * (1.0 + 0.002 * rng.normal());
    xyz.insert(xyz.end(), {radius * r * std::cos(phi), radius * r * std::sin(phi), radius * z});
  }
  const PointKdTree tree(xyz);
  const std::vector<double> normals = sspc::engine::estimate_normals(tree);
  require_unit(normals);
  const AngleStats s = angle_stats(normals, [&](std::size_t i, double e[3]) {
    const double len = std::sqrt(xyz[3 * i] * xyz[3 * i] + xyz[3 * i + 1] * xyz[3 * i + 1] +
                                 xyz[3 * i + 2] * xyz[3 * i + 2]);
    for (int c = 0; c < 3; ++c) e[c] = xyz[3 * i + c] / len;
  });
  INFO("mean " << s.mean << " max " << s.max);
  REQUIRE(s.mean < 2.0);
  REQUIRE(s.max < 6.0);
}

TEST_CASE("normal estimation rejects k = 0", "[metrics][normals][errors]") {
  const std::vector<double> xyz = sspc::test::plane_grid(3, 3, 1.0);
  const PointKdTree tree(xyz);
  try {
    sspc::engine::estimate_normals(tree, 0);
    FAIL("no error");
  } catch (const sspc::Error& e) {
    REQUIRE(e.code() == sspc::ErrorCode::InvalidArgument);
  }
}

TEST_CASE("median spacing of a regular grid is its step", "[metrics][spacing]") {
  for (const double step : {0.25, 0.001, 3.0}) {
    const std::vector<double> xyz = sspc::test::plane_grid(31, 17, step);
    const PointKdTree tree(xyz);
    INFO("step " << step);
    REQUIRE(sspc::engine::median_nn_spacing(tree) == Approx(step).epsilon(1e-12));
  }
  // With exactly representable coordinates the distances are exact.
  const std::vector<double> xyz = sspc::test::plane_grid(10, 10, 0.125);
  const PointKdTree tree(xyz);
  REQUIRE(sspc::engine::median_nn_spacing(tree) == 0.125);
}

TEST_CASE("nearest-neighbour distances exclude the point itself but not duplicates",
          "[metrics][spacing]") {
  // 0 and 1 coincide; 2 is 3 away from them; 3 is 4 away from 2.
  const std::vector<double> xyz = {0, 0, 0, 0, 0, 0, 3, 0, 0, 3, 4, 0};
  const PointKdTree tree(xyz);
  const std::vector<double> d = sspc::engine::nearest_neighbour_distances(tree);
  REQUIRE(d == std::vector<double>{0.0, 0.0, 3.0, 4.0});
  REQUIRE(sspc::engine::median_nn_spacing(tree) == 1.5);
}

TEST_CASE("median_in_place takes the middle value or the mean of the two", "[metrics][spacing]") {
  std::vector<double> odd = {9, 1, 5, 3, 7};
  REQUIRE(sspc::engine::median_in_place(odd) == 5.0);
  std::vector<double> even = {10, 1, 3, 2};
  REQUIRE(sspc::engine::median_in_place(even) == 2.5);
  std::vector<double> one = {4};
  REQUIRE(sspc::engine::median_in_place(one) == 4.0);
  std::vector<double> none;
  try {
    sspc::engine::median_in_place(none);
    FAIL("no error");
  } catch (const sspc::Error& e) {
    REQUIRE(e.code() == sspc::ErrorCode::InvalidArgument);
  }
}

TEST_CASE("spacing needs at least two points", "[metrics][spacing][errors]") {
  const std::vector<double> xyz = {1, 2, 3};
  const PointKdTree tree(xyz);
  try {
    sspc::engine::median_nn_spacing(tree);
    FAIL("no error");
  } catch (const sspc::Error& e) {
    REQUIRE(e.code() == sspc::ErrorCode::InvalidArgument);
    REQUIRE(std::string(e.what()).find("1 point") != std::string::npos);
  }
}
