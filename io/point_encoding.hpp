#pragma once
// Point records as the PLY, PCD and XYZ writers lay them out: x y z and
// optionally nx ny nz per point, all as float or all as double, either
// binary in a chosen byte order or as text with the shortest exact numbers.
#include <vector>

#include "io/point_block.hpp"

namespace sspc::io {

struct RecordLayout {
  bool normals = false;           // the block must then carry normals
  bool double_precision = false;  // doubles instead of floats
};

// Appends one record per point of `block` to `out`.
void append_binary_records(std::vector<char>& out, const PointBlock& block,
                           RecordLayout layout, bool big_endian);
// One line per point, values separated by `separator`.
void append_text_records(std::vector<char>& out, const PointBlock& block,
                         RecordLayout layout, char separator);

}  // namespace sspc::io
