#include "streaming/cloud_loader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/point_format.hpp"

namespace sspc::streaming {

namespace {
constexpr std::size_t kBlockPoints = 1 << 16;

// Appends the finite points of `block` to `out`; returns how many were not.
std::uint64_t append_finite(const io::PointBlock& block, io::PointBlock& out) {
  std::uint64_t dropped = 0;
  for (std::size_t i = 0; i < block.size(); ++i) {
    const double* p = &block.xyz[3 * i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      ++dropped;
      continue;
    }
    out.append(block, i);
  }
  return dropped;
}
}  // namespace

LoadedCloud load_cloud(const std::string& path) {
  auto reader = io::open_point_reader(path);
  LoadedCloud cloud;
  cloud.declared_points = reader->point_count();
  cloud.points.xyz.reserve(3 * cloud.declared_points);
  if (reader->has_normals()) cloud.points.normals.reserve(3 * cloud.declared_points);
  // PointBlock::append copies only the fields the target already has.
  cloud.points.set_attribute_fields(reader->attribute_fields());
  io::PointBlock block;
  while (reader->read(block, kBlockPoints) > 0)
    cloud.dropped_non_finite += append_finite(block, cloud.points);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  cloud.bbox_min = {kInf, kInf, kInf};
  cloud.bbox_max = {-kInf, -kInf, -kInf};
  const auto& xyz = cloud.points.xyz;
  for (std::size_t i = 0; i < xyz.size(); i += 3)
    for (int a = 0; a < 3; ++a) {
      cloud.bbox_min[a] = std::min(cloud.bbox_min[a], xyz[i + a]);
      cloud.bbox_max[a] = std::max(cloud.bbox_max[a], xyz[i + a]);
    }
  if (xyz.empty()) cloud.bbox_min = cloud.bbox_max = {0, 0, 0};
  return cloud;
}

}  // namespace sspc::streaming
