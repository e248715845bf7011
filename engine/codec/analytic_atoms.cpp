#include "engine/codec/analytic_atoms.hpp"

#include <cmath>

namespace sspc::engine {

Eigen::MatrixXd analytic_atoms(const RadialGrid& grid) {
  const int b = grid.bins();
  Eigen::MatrixXd atoms(grid.samples(), 6);
  for (int i = 0; i < b; ++i)
    for (int j = 0; j < b; ++j) {
      const int s = i * b + j;
      const double u = grid.sample_u(s) / grid.radius(), v = grid.sample_v(s) / grid.radius();
      const double w = grid.weight(s);
      atoms.row(s) << w, w * u, w * v, w * u * u, w * u * v, w * v * v;
    }
  // On coarse grids a monomial can vanish at every sample (uv at B = 4):
  // such a column is rounding noise and is left out.
  const double reference = atoms.col(0).norm();
  Eigen::MatrixXd kept(atoms.rows(), atoms.cols());
  Eigen::Index count = 0;
  for (Eigen::Index c = 0; c < atoms.cols(); ++c)
    if (atoms.col(c).norm() > 1e-9 * reference) kept.col(count++) = atoms.col(c).normalized();
  kept.conservativeResize(Eigen::NoChange, count);
  return kept;
}

}  // namespace sspc::engine
