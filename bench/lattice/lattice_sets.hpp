#pragma once
// Lattice point sets to measure engine/coding/lattice_point_coder on:
// generated ones (uniform in a cube, a noisy plane, a sphere) and real
// clouds quantised the way G-PCC's octree quantises them, so that rates can
// be set beside shared/peers/peers.csv.
#include <cstdint>
#include <vector>

#include "engine/coding/lattice_point_coder.hpp"
#include "io/point_block.hpp"

namespace sspc::bench {

struct LatticeSet {
  std::vector<engine::LatticeCell> cells;  // distinct
  int depth = 0;
  std::uint64_t input_points = 0;  // before cells that coincide were merged
};

// `count` distinct cells drawn uniformly from the cube of side 2^depth.
LatticeSet uniform_cells(std::uint64_t count, int depth, std::uint64_t seed);

// z = 0.3 x + 0.2 y + noise over [0, 1]^2 with `samples` points, noise sigma
// `noise`, quantised at `step`.
LatticeSet noisy_plane(std::uint64_t samples, double noise, double step, std::uint64_t seed);

// The unit sphere with `samples` points, radial noise `noise`, quantised at
// `step`.
LatticeSet noisy_sphere(std::uint64_t samples, double noise, double step, std::uint64_t seed);

// About `count` cells (the nearest square) of a smooth wavy height field,
// one per (x, y) column: a dense surface.
LatticeSet height_field_cells(std::uint64_t count);

// Cells of side step = largest bounding-box side / 2^grid_bits from the box
// minimum, depth ceil(grid_bits): G-PCC's "depth b" grids.
LatticeSet quantised_cloud(const io::PointBlock& points, double grid_bits);

// The cells of `xyz` (x0 y0 z0 x1 ...) at `step` from `origin`, duplicates
// merged, depth the least that holds them.
LatticeSet quantise(const std::vector<double>& xyz, const double origin[3], double step);

}  // namespace sspc::bench
