#include "streaming/nearest_attributes.hpp"

#include <cstdint>

#include "engine/geometry/kd_tree.hpp"

namespace sspc::streaming {

void take_nearest_attributes(const io::PointBlock& from, io::PointBlock& to) {
  to.attributes = {};
  to.set_attribute_fields(from.attributes.fields());
  // A tile with no point at its stored density has no attribute value
  // coded at all; it gives no point either, as its stored-density decode.
  if (from.size() == 0) to.xyz.clear();
  if (to.size() == 0) return;
  const engine::PointKdTree tree(from.xyz);
  for (std::size_t i = 0; i < to.size(); ++i) {
    std::uint32_t nearest = 0;
    double distance_sq = 0;
    tree.knn_search(&to.xyz[3 * i], 1, &nearest, &distance_sq);
    to.attributes.append(from.attributes, nearest);
  }
}

}  // namespace sspc::streaming
