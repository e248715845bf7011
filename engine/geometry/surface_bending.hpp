#pragma once
// How far a surface bends away from a plane over discs of a given radius,
// measured on a deterministic subset of points. A patch is a height map
// over its seed's tangent plane: where the surface stays flat over a wider
// disc, fewer and larger patches hold the same shapes. The tiles' radius
// rule (streaming/tile_encoding.cpp, --flat-radius) reads it.
#include <cstddef>
#include <span>

#include "engine/geometry/point_hash_grid.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

// Per sampled point, the RMS distance of the points within `radius` to
// their least-squares plane, less the scanner noise `noise` (in
// quadrature), over the radius: about 0.14 kR on a surface of curvature
// k, about t / 2R where two layers t apart share the disc, 0 on a plane.
// Returns the `quantile` (0 to 1; 0.5 the median) of that bending over
// `sample_count` points at a fixed stride over the first `candidates`
// points of xyz (which the grid was built from); 0 when none has enough
// neighbours to fit a plane.
double bending_quantile(std::span<const double> xyz, const PointHashGrid& grid, double radius, double noise,
                        double quantile, std::size_t sample_count, std::size_t candidates,
                        const PieceRunner& run = {});

}  // namespace sspc::engine
