#pragma once
// Shared by the parameter tests: bitwise equality of two parameter sets and
// the spacing of a regular scan they are derived from.
#include <cstring>

#include "engine/codec/codec_parameters.hpp"
#include "engine/geometry/spacing_estimator.hpp"

namespace sspc::test {

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

inline bool identical(const engine::CodecParameters& a, const engine::CodecParameters& b) {
  return same_bits(a.radius, b.radius) && a.bins == b.bins && a.min_neighbors == b.min_neighbors &&
         same_bits(a.seed_step, b.seed_step) && a.normal_bits == b.normal_bits &&
         a.angle_bits == b.angle_bits && a.atoms == b.atoms && a.sparsity == b.sparsity &&
         same_bits(a.target_error, b.target_error) && same_bits(a.omp_error, b.omp_error) &&
         same_bits(a.coefficient_step, b.coefficient_step) && same_bits(a.dead_zone, b.dead_zone) &&
         a.dictionary_bits == b.dictionary_bits && same_bits(a.direct_error, b.direct_error) &&
         same_bits(a.direct_step, b.direct_step) && a.error_bound == b.error_bound &&
         a.tile_radius_scales == b.tile_radius_scales && a.direct_sweeps == b.direct_sweeps &&
         a.kept_points == b.kept_points && a.direct_point_fill == b.direct_point_fill &&
         same_bits(a.input_spacing, b.input_spacing) && same_bits(a.radius_growth.factor, b.radius_growth.factor) &&
         a.radius_growth.stop_known == b.radius_growth.stop_known &&
         same_bits(a.radius_growth.stop_error, b.radius_growth.stop_error) &&
         a.seed_cells_by_lattice == b.seed_cells_by_lattice && a.dictionary_fits == b.dictionary_fits;
}

// A regular scan 0.01 apart with 0.0007 of noise.
inline engine::SpacingEstimate grid_spacing() {
  engine::SpacingEstimate s;
  s.median_nn_distance = 0.01;
  s.surface_density = 1e4;
  s.plane_fit_residual = 0.0007;
  return s;
}

}  // namespace sspc::test
