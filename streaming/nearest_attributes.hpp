#pragma once
// Attributes for points decoded at another density than the stored one.
// A tile's attribute streams are coded over its stored-density points, in
// an order built from those very points (tile_attributes.hpp), so they
// decode on those points alone; a point sampled at another spacing takes
// the values of the nearest of them. Every value given is then one the
// decoder gives at the stored density (a categorical class stays a class
// the input had), from a point at most about half a stored spacing away on
// the same surface.
#include "io/point_block.hpp"

namespace sspc::streaming {

// Gives each point of `to` (coordinates only, no attribute fields yet) the
// attribute row of its nearest point in `from`, whose fields it takes.
// When `from` holds no point, `to` is emptied: nothing was coded there.
void take_nearest_attributes(const io::PointBlock& from, io::PointBlock& to);

}  // namespace sspc::streaming
