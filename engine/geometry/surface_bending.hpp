#pragma once
// How far a surface bends away from a plane over discs of a given radius,
// measured on a deterministic subset of points. A patch is a height map
// over its seed's tangent plane: where the surface curves or folds within
// R, its heights leave the few shapes a sparse code captures well, and a
// smaller R serves it better. The codec's adaptive radius reads it.
#include <cstddef>
#include <span>

#include "engine/geometry/point_hash_grid.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

// Per sampled point, the RMS distance of the points within `radius` to
// their least-squares plane, less the scanner noise `noise` (in
// quadrature), over the radius: about 0.14 kR on a surface of curvature
// k, about t / 2R where two layers t apart share the disc, 0 on a plane.
// Returns the median over `sample_count` points at a fixed stride over the
// first `candidates` points of xyz (which the grid was built from); 0 when
// none has enough neighbours to fit a plane.
double median_bending(std::span<const double> xyz, const PointHashGrid& grid, double radius, double noise,
                      std::size_t sample_count, std::size_t candidates, const PieceRunner& run = {});

}  // namespace sspc::engine
