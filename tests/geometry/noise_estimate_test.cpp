// The noise estimate (SpacingEstimate::plane_fit_residual) on clouds that
// carry what real scans carry: clusters of exact copies, a spinning
// sensor's dense returns off its own vehicle, a few spots sampled many
// times over. Each case also measures the plain median over sampled points
// of the 16-NN plane residual, the rule the estimate once had, to show
// that the case would fool it.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/local_frame.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {

using sspc::engine::estimate_spacing;
using sspc::engine::PointKdTree;
using sspc::test::CloudRng;

// The median over 4096 points at a fixed stride of the RMS distance of each
// one's 17 nearest points (itself included, copies and all) to their plane.
double point_median_residual(const std::vector<double>& xyz) {
  const PointKdTree tree(xyz);
  const std::size_t n = xyz.size() / 3, samples = std::min<std::size_t>(4096, n);
  std::vector<std::uint32_t> indices(17);
  std::vector<double> dist_sq(17), residuals;
  for (std::size_t s = 0; s < samples; ++s) {
    const std::size_t i = s * n / samples;
    const std::size_t found = tree.knn_search(&xyz[3 * i], 17, indices.data(), dist_sq.data());
    residuals.push_back(std::sqrt(sspc::engine::principal_axes(xyz, {indices.data(), found}).variances(0)));
  }
  std::nth_element(residuals.begin(), residuals.begin() + residuals.size() / 2, residuals.end());
  return residuals[residuals.size() / 2];
}

// A plane's points in the file order a scanner gives: copies come out
// interleaved with the rest, not at the end.
std::vector<double> interleave(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out;
  const std::size_t na = a.size() / 3, nb = b.size() / 3;
  for (std::size_t i = 0, j = 0; i < na || j < nb;) {
    if (i < na && (j >= nb || i * nb <= j * na)) out.insert(out.end(), &a[3 * i], &a[3 * i + 3]), ++i;
    else out.insert(out.end(), &b[3 * j], &b[3 * j + 3]), ++j;
  }
  return out;
}

// Copies of `share` times the plane's points, in clusters of `size` copies
// of one point each, spread evenly over the file.
std::vector<double> with_copies(const std::vector<double>& plane, double share, int size) {
  const std::size_t n = plane.size() / 3;
  const auto clusters = static_cast<std::size_t>(share * static_cast<double>(n)) / static_cast<std::size_t>(size);
  std::vector<double> copies;
  for (std::size_t c = 0; c < clusters; ++c)
    for (int k = 0; k < size; ++k) copies.insert(copies.end(), &plane[3 * (c * n / clusters)], &plane[3 * (c * n / clusters) + 3]);
  return interleave(plane, copies);
}

}  // namespace

TEST_CASE("clusters of exact copies do not make a noisy surface read as noiseless", "[geometry][spacing][noise]") {
  CloudRng rng(51);
  const std::vector<double> plane = sspc::test::noisy_disc(30000, {0, 0, 0}, {0.2, -0.1, 1}, 1.0, 0.002, rng);
  const double clean = estimate_spacing(PointKdTree(plane)).plane_fit_residual;
  const double clean_by_point = point_median_residual(plane);
  // As many copies as points, 16 of each copied point (a sensor repeating
  // its returns): most neighbourhoods hold a cluster.
  const std::vector<double> copied = with_copies(plane, 1.0, 16);
  CHECK(point_median_residual(copied) < 0.5 * clean_by_point);
  CHECK(estimate_spacing(PointKdTree(copied)).plane_fit_residual == Approx(clean).epsilon(0.03));
  // A tenth of the points copied, once or in clusters: the median by point
  // reads a few per cent low, the estimate holds.
  for (const int size : {1, 4, 16}) {
    const std::vector<double> tenth = with_copies(plane, 0.1, size);
    CHECK(point_median_residual(tenth) < 0.99 * clean_by_point);
    CHECK(estimate_spacing(PointKdTree(tenth)).plane_fit_residual == Approx(clean).epsilon(0.01));
  }
}

TEST_CASE("a spinning sensor's returns from its own vehicle do not set the noise", "[geometry][spacing][noise]") {
  // 32 rings over a street, range noise 2 cm, plus returns off the roof and
  // a pillar within a metre of the sensor (half the frame, much less
  // noisy at that range), a tenth of the frame exact copies of them.
  const double sigma = 0.02;
  const std::vector<double> rings = sspc::test::ring_scan(32, 400, sigma, 53);
  const std::size_t n = rings.size() / 3;
  CloudRng rng(54);
  std::vector<double> near;
  while (near.size() / 3 < n) {
    const double azimuth = rng.uniform(-std::numbers::pi, std::numbers::pi), r = rng.uniform(0.35, 0.95);
    near.insert(near.end(), {r * std::cos(azimuth), r * std::sin(azimuth), -0.25 + 0.0005 * rng.normal()});
  }
  for (std::size_t k = 0; k < n / 10; ++k) {
    const std::size_t j = 3 * static_cast<std::size_t>(rng.uniform(0, static_cast<double>(near.size() / 3 - 1)));
    near.insert(near.end(), {near[j], near[j + 1], near[j + 2]});
  }
  const std::vector<double> xyz = interleave(rings, near);
  CHECK(point_median_residual(xyz) < 0.7 * point_median_residual(rings));
  CHECK(estimate_spacing(PointKdTree(xyz)).plane_fit_residual ==
        Approx(estimate_spacing(PointKdTree(rings)).plane_fit_residual).epsilon(0.05));
}

TEST_CASE("a few densely sampled spots do not set the noise of the whole surface", "[geometry][spacing][noise]") {
  CloudRng rng(57);
  const double sigma = 0.002;
  const std::vector<double> plane = sspc::test::noisy_disc(20000, {0, 0, 0}, {0, 0, 1}, 1.0, sigma, rng);
  // Three spots of radius 2 cm holding 1.5 times the plane's points between
  // them, with a tenth of its noise: a scanner that dwelt there.
  std::vector<double> spots;
  for (const Eigen::Vector3d& centre : {Eigen::Vector3d(0.3, 0.2, 0), Eigen::Vector3d(-0.5, 0.1, 0),
                                       Eigen::Vector3d(0.1, -0.6, 0)}) {
    const std::vector<double> spot = sspc::test::noisy_disc(10000, centre, {0, 0, 1}, 0.02, 0.1 * sigma, rng);
    spots.insert(spots.end(), spot.begin(), spot.end());
  }
  const std::vector<double> xyz = interleave(plane, spots);
  CHECK(point_median_residual(xyz) < 0.3 * point_median_residual(plane));
  CHECK(estimate_spacing(PointKdTree(xyz)).plane_fit_residual == Approx(sigma).epsilon(0.2));
  CHECK(estimate_spacing(PointKdTree(xyz)).plane_fit_residual ==
        Approx(estimate_spacing(PointKdTree(plane)).plane_fit_residual).epsilon(0.1));
}

TEST_CASE("an evenly sampled surface reads the same noise by area as by point", "[geometry][spacing][noise]") {
  CloudRng rng(59);
  const double sigma = 0.003;
  const std::vector<double> plane = sspc::test::noisy_disc(40000, {1, 2, 3}, {1, 1, 1}, 1.0, sigma, rng);
  CHECK(estimate_spacing(PointKdTree(plane)).plane_fit_residual == Approx(point_median_residual(plane)).epsilon(0.05));
}
