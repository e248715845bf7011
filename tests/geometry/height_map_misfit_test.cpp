// height_map_misfits on surfaces whose misfit is known: a noisy plane (the
// noise, or nothing once it is taken out), a sphere (which a plane misses
// and a height map holds), and a corrugation that the map holds over small
// discs and averages away over wide ones, whose cells are then too coarse;
// and the same surface sampled at four times the density reads the same.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/geometry/height_map_misfit.hpp"
#include "engine/geometry/point_hash_grid.hpp"
#include "engine/geometry/surface_bending.hpp"
#include "tests/geometry/test_cloud.hpp"

namespace {
using sspc::engine::height_map_misfits;
using sspc::engine::PointHashGrid;
using sspc::engine::quantile_of;
using sspc::test::CloudRng;

constexpr std::size_t kSamples = 256;
constexpr int kBins = 16;

double misfit(const std::vector<double>& xyz, double radius, double noise = 0) {
  const PointHashGrid grid(xyz, radius);
  return quantile_of(height_map_misfits(xyz, grid, radius, kBins, noise, kSamples, xyz.size() / 3), 0.5);
}

// n points uniform over [0, side]^2 at heights amplitude sin(2 pi x / wavelength).
std::vector<double> corrugation(std::size_t n, double side, double amplitude, double wavelength, CloudRng& rng) {
  std::vector<double> xyz;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = rng.uniform(0, side), y = rng.uniform(0, side);
    xyz.insert(xyz.end(), {x, y, amplitude * std::sin(2 * std::numbers::pi * x / wavelength)});
  }
  return xyz;
}
}  // namespace

TEST_CASE("a plane's height maps miss it by its noise alone", "[geometry][misfit]") {
  CloudRng rng(21);
  const double sigma = 0.01;
  const std::vector<double> xyz = sspc::test::noisy_disc(40000, {0, 0, 0}, {0.3, -0.2, 1}, 10, sigma, rng);
  CHECK(misfit(sspc::test::grid_plane(100, 100, 0.1), 0.8) < 1e-9);
  // Left in, the noise reads as sigma: what the map follows of it on its
  // own points it adds between them.
  const double with_noise = misfit(xyz, 0.8);
  CHECK(with_noise > 0.9 * sigma);
  CHECK(with_noise < 1.05 * sigma);
  CHECK(misfit(xyz, 0.8, sigma) < 0.35 * sigma);
}

TEST_CASE("a sphere is held by its height maps where a plane misses it", "[geometry][misfit]") {
  CloudRng rng(22);
  const double rho = 3;
  std::vector<double> xyz;
  for (std::size_t i = 0; i < 200000; ++i) {
    const Eigen::Vector3d d = rng.direction();
    xyz.insert(xyz.end(), {rho * d.x(), rho * d.y(), rho * d.z()});
  }
  const double r = 1;
  const PointHashGrid grid(xyz, r);
  const double plane_miss = r * sspc::engine::bending_quantile(xyz, grid, r, 0, 0.5, kSamples, xyz.size() / 3);
  CHECK(plane_miss > 0.03);
  CHECK(misfit(xyz, r) < 0.05 * plane_miss);
}

TEST_CASE("a corrugation finer than a wide disc's cells is averaged away", "[geometry][misfit]") {
  CloudRng rng(23);
  const double amplitude = 0.05, wavelength = 1;
  const std::vector<double> xyz = corrugation(200000, 16, amplitude, wavelength, rng);
  // Over a disc of half the wavelength the cells are a sixteenth of it.
  const double small = misfit(xyz, 0.5 * wavelength);
  // Over four wavelengths a cell spans half of one: its average is about
  // nothing, and the map misses by about the sine's RMS.
  const double wide = misfit(xyz, 4 * wavelength);
  CHECK(small < 0.15 * amplitude);
  CHECK(wide > 0.5 * amplitude);
  CHECK(wide < 0.8 * amplitude);
}

TEST_CASE("a surface reads the same misfit at a quarter of its density", "[geometry][misfit]") {
  CloudRng rng(24);
  // Both at least bins^2 points per disc, as the radius rule reads them.
  const double amplitude = 0.05, wavelength = 2, sigma = 0.01;
  for (const double radius : {1.0, 2.0}) {
    INFO("radius " << radius);
    std::vector<double> dense = corrugation(400000, 16, amplitude, wavelength, rng);
    for (std::size_t i = 2; i < dense.size(); i += 3) dense[i] += sigma * rng.normal();
    std::vector<double> sparse;
    for (std::size_t i = 0; i < dense.size() / 3; i += 4) sparse.insert(sparse.end(), &dense[3 * i], &dense[3 * i + 3]);
    const double a = misfit(dense, radius, sigma), b = misfit(sparse, radius, sigma);
    CHECK(a > 0.1 * sigma);
    // Within a tenth of the noise (0.20 and 0.27 sigma over discs of 1,
    // 0.64 and 0.64 over discs of 2).
    CHECK(std::abs(a - b) < 0.1 * sigma);
  }
}
