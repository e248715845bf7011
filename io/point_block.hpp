#pragma once
// A block of points as io/ moves them: interleaved coordinates, optional
// interleaved normals, and the attributes the input carries (a table with
// no fields when it has none). Plain vectors, no Eigen, so io/ stays
// independent of the math; engine/ reads the same memory through std::span
// without a copy.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "io/order_in_place.hpp"
#include "io/point_attributes.hpp"

namespace sspc::io {

struct PointBlock {
  std::vector<double> xyz;     // 3 * size(): x0 y0 z0 x1 y1 z1 ...
  std::vector<float> normals;  // empty, or 3 * size()
  AttributeTable attributes;   // no fields, or size() rows

  std::size_t size() const { return xyz.size() / 3; }
  bool has_normals() const { return !normals.empty(); }
  // Appends point i of `from` (and its normal when `from` has normals).
  void append(const PointBlock& from, std::size_t i) {
    xyz.insert(xyz.end(), &from.xyz[3 * i], &from.xyz[3 * i] + 3);
    if (from.has_normals()) normals.insert(normals.end(), &from.normals[3 * i], &from.normals[3 * i] + 3);
    if (from.attributes.has_fields()) attributes.append(from.attributes, i);
  }
  // Appends every point of `from`, whose layout must be the same.
  void append_all(const PointBlock& from) {
    xyz.insert(xyz.end(), from.xyz.begin(), from.xyz.end());
    normals.insert(normals.end(), from.normals.begin(), from.normals.end());
    if (from.attributes.has_fields()) attributes.append_all(from.attributes);
  }
  // Point k becomes what point order[k] was, with its normal and
  // attributes; `order` must be a permutation of [0, size()).
  // Reordered a coordinate at a time, with a scratch column of a third of
  // their size (io/order_in_place.hpp).
  void reorder(std::span<const std::uint32_t> order) {
    order_by_component(std::span<double>(xyz), 3, order);
    if (has_normals()) order_by_component(std::span<float>(normals), 3, order);
    if (attributes.has_fields()) attributes.reorder(order);
  }
  // Drops the points, keeps the attribute fields.
  void clear() {
    xyz.clear();
    normals.clear();
    attributes.clear();
  }
  // Makes the table hold `fields` (emptied when they differ).
  void set_attribute_fields(const std::vector<AttributeField>& fields) {
    if (attributes.fields() != fields) attributes = AttributeTable(fields);
  }
};

}  // namespace sspc::io
