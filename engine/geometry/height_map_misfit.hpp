#pragma once
// How closely the codec's height maps (engine/geometry/height_map_builder)
// can hold a surface over discs of a given radius, measured on a
// deterministic subset of points. A wider disc holds more of the surface
// in one patch but averages its detail over coarser cells: the radius rule
// (streaming/tile_encoding.cpp) takes the widest disc whose maps still
// follow the points within a share of the error asked for.
#include <cstddef>
#include <span>
#include <vector>

#include "engine/geometry/point_hash_grid.hpp"
#include "engine/geometry/strided_samples.hpp"  // quantile_of, for the misfits
#include "engine/piece_runner.hpp"

namespace sspc::engine {

// Per sampled point, the RMS distance of the points within `radius` of it
// to the height map of `bins` built over their principal plane (before
// sparse coding and quantization), the scanner noise `noise` taken out in
// quadrature. `sample_count` points at a fixed stride over the first
// `candidates` points of xyz (which the grid was built from); points with
// fewer than a few neighbours give no value.
std::vector<double> height_map_misfits(std::span<const double> xyz, const PointHashGrid& grid, double radius,
                                       int bins, double noise, std::size_t sample_count, std::size_t candidates,
                                       const PieceRunner& run = {});

}  // namespace sspc::engine
