// Analytic atoms: weighted unit-norm monomials 1, u, v, u^2, uv, v^2 over the
// radial grid. The grid's angular symmetry makes every pair orthogonal
// except the three even ones (1, u^2, v^2), which stay independent.
#include <catch2/catch.hpp>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "engine/codec/analytic_atoms.hpp"
#include "engine/geometry/radial_grid.hpp"

namespace {
using sspc::engine::analytic_atoms;
using sspc::engine::RadialGrid;

bool even_pair(int a, int b) {
  auto even = [](int k) { return k == 0 || k == 3 || k == 5; };
  return a != b && even(a) && even(b);
}
}  // namespace

TEST_CASE("analytic atoms are unit-norm weighted monomials", "[codec][analytic_atoms]") {
  for (int bins : {5, 8, 16, 32}) {
    const RadialGrid grid(bins, 2.5);
    const Eigen::MatrixXd atoms = analytic_atoms(grid);
    REQUIRE(atoms.rows() == grid.samples());
    REQUIRE(atoms.cols() == 6);
    for (Eigen::Index c = 0; c < 6; ++c) CHECK(atoms.col(c).norm() == Approx(1).epsilon(1e-12));
    // Oracle: the weighted monomial sampled at each (r_i, theta_j), normalised.
    Eigen::MatrixXd expected(grid.samples(), 6);
    for (int i = 0; i < bins; ++i)
      for (int j = 0; j < bins; ++j) {
        const int s = i * bins + j;
        const double r = grid.ring_radius(i) / grid.radius();
        const double u = r * std::cos(grid.angle(j)), v = r * std::sin(grid.angle(j));
        const double w = grid.weight(s);
        expected.row(s) << w, w * u, w * v, w * u * u, w * u * v, w * v * v;
      }
    for (Eigen::Index c = 0; c < 6; ++c) expected.col(c) /= expected.col(c).norm();
    CHECK((atoms - expected).cwiseAbs().maxCoeff() < 1e-14);
  }
}

TEST_CASE("analytic atoms are orthogonal where symmetry says so", "[codec][analytic_atoms]") {
  for (int bins : {5, 8, 16, 32}) {
    const RadialGrid grid(bins, 1.0);
    const Eigen::MatrixXd atoms = analytic_atoms(grid);
    const Eigen::MatrixXd gram = atoms.transpose() * atoms;
    INFO("bins " << bins);
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) {
        INFO("atoms " << a << ", " << b);
        if (a == b) continue;
        if (even_pair(a, b)) {
          CHECK(std::abs(gram(a, b)) < 0.95);
        } else {
          CHECK(std::abs(gram(a, b)) < 1e-12);
        }
      }
    // Independent: the Gram matrix is well away from singular.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(gram);
    CHECK(solver.eigenvalues().minCoeff() > 0.05);
  }
}

// At bins = 4 the angles are multiples of pi/2, where uv vanishes: the grid
// cannot hold that atom, so it is left out rather than normalised rounding
// noise.
TEST_CASE("analytic atoms stay independent at the smallest grid",
          "[codec][analytic_atoms]") {
  const RadialGrid grid(4, 1.0);
  const Eigen::MatrixXd atoms = analytic_atoms(grid);
  REQUIRE(atoms.cols() == 5);
  const Eigen::MatrixXd gram = atoms.transpose() * atoms;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(gram);
  CHECK(solver.eigenvalues().minCoeff() > 0.05);
}
