#pragma once
// The --bbox option's six numbers as a box, for every command that takes one.
#include <vector>

#include "streaming/decompressor.hpp"

namespace sspc::tools {

// x0,y0,z0,x1,y1,z1. Throws InvalidArgument unless six finite numbers with
// min <= max on each axis.
streaming::QueryBox query_box(const std::vector<double>& v);

}  // namespace sspc::tools
