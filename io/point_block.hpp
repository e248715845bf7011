#pragma once
// A block of points as io/ moves them: interleaved coordinates, optional
// interleaved normals. Plain vectors, no Eigen, so io/ stays independent of
// the math; engine/ reads the same memory through std::span without a copy.
#include <cstddef>
#include <vector>

namespace sspc::io {

struct PointBlock {
  std::vector<double> xyz;     // 3 * size(): x0 y0 z0 x1 y1 z1 ...
  std::vector<float> normals;  // empty, or 3 * size()

  std::size_t size() const { return xyz.size() / 3; }
  bool has_normals() const { return !normals.empty(); }
  // Appends point i of `from` (and its normal when `from` has normals).
  void append(const PointBlock& from, std::size_t i) {
    xyz.insert(xyz.end(), &from.xyz[3 * i], &from.xyz[3 * i] + 3);
    if (from.has_normals()) normals.insert(normals.end(), &from.normals[3 * i], &from.normals[3 * i] + 3);
  }
  void clear() {
    xyz.clear();
    normals.clear();
  }
};

}  // namespace sspc::io
