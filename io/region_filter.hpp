#pragma once
// A reader that hands on only the points inside a closed box, so that
// every stage after it (and every pass over the input) sees the same
// cropped cloud. The box also goes to the reader it wraps as a region hint
// (PointReaderOptions::region), so a COPC file reads only the octree
// nodes that meet it.
#include <array>
#include <memory>
#include <string>

#include "io/point_format.hpp"
#include "io/point_reader.hpp"

namespace sspc::io {

// x0, y0, z0, x1, y1, z1; min <= max on each axis (InvalidArgument
// otherwise). A point is kept when min <= p <= max on every axis, so a
// non-finite point never is.
using RegionBox = std::array<double, 6>;

bool region_contains(const RegionBox& box, const double* p);

// `inner` with the points outside `box` left out. Its point_count() is the
// inner reader's (points read before cropping), and the blocks it gives
// may hold fewer points than asked even before the end.
std::unique_ptr<PointReader> keep_inside(std::unique_ptr<PointReader> inner, const RegionBox& box);

// open_point_reader with `box` as the region hint, then keep_inside.
std::unique_ptr<PointReader> open_cropped_reader(const std::string& path, const RegionBox& box,
                                                 PointReaderOptions options = {});

}  // namespace sspc::io
