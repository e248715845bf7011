#pragma once
// Loads a point file into memory for in-core compression of one tile,
// dropping (and counting) points with non-finite coordinates; the points
// keep the attributes the file carries.
#include <array>
#include <cstdint>
#include <string>

#include "io/point_block.hpp"

namespace sspc::streaming {

struct LoadedCloud {
  io::PointBlock points;
  std::uint64_t declared_points = 0;
  std::uint64_t dropped_non_finite = 0;
  std::array<double, 3> bbox_min{};
  std::array<double, 3> bbox_max{};
};

LoadedCloud load_cloud(const std::string& path);

}  // namespace sspc::streaming
