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
  void clear() {
    xyz.clear();
    normals.clear();
  }
};

}  // namespace sspc::io
