#pragma once
// The smooth shapes every patch needs (offset from seed quantization, tilt
// from frame quantization, curvature), as weighted unit-norm atoms over the
// radial grid: K-SVD starts from them, and they stand in for a dictionary
// when a tile has too few patches to learn one.
#include <Eigen/Core>

#include "engine/geometry/radial_grid.hpp"

namespace sspc::engine {

// k by (at most) 6: 1, u, v, u^2, uv, v^2 (u, v in units of R), weighted,
// unit norm; monomials that vanish on every sample of the grid are left out.
Eigen::MatrixXd analytic_atoms(const RadialGrid& grid);

}  // namespace sspc::engine
