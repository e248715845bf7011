#include "engine/codec/analytic_atoms.hpp"

#include <cmath>

namespace sspc::engine {

Eigen::MatrixXd analytic_atoms(const RadialGrid& grid) {
  const int b = grid.bins();
  Eigen::MatrixXd atoms(grid.samples(), 6);
  for (int i = 0; i < b; ++i)
    for (int j = 0; j < b; ++j) {
      const int s = i * b + j;
      const double r = grid.ring_radius(i) / grid.radius();
      const double u = r * std::cos(grid.angle(j)), v = r * std::sin(grid.angle(j));
      const double w = grid.weight(s);
      atoms.row(s) << w, w * u, w * v, w * u * u, w * u * v, w * v * v;
    }
  for (Eigen::Index c = 0; c < atoms.cols(); ++c) atoms.col(c).normalize();
  return atoms;
}

}  // namespace sspc::engine
