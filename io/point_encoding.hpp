#pragma once
// Point records as the PLY, PCD and XYZ writers lay them out: x y z and
// optionally nx ny nz per point, all as float or all as double, then the
// attribute columns, each in its own type; either binary in a chosen byte
// order or as text with the shortest exact numbers.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "io/point_attributes.hpp"
#include "io/point_block.hpp"

namespace sspc::io {

// One attribute value per record, after the coordinates and normals.
struct AttributeColumn {
  std::size_t field = 0;  // index in the block's attribute table
  // As written: the field's own type, or F64 for a 64-bit integer where the
  // format has no such type (PLY).
  ScalarType type = ScalarType::F32;
  // Colour packed as PCL does: 3, fields red green blue (uint8) in one
  // 32-bit value 0xAARRGGBB with alpha 255; 4, fields red green blue alpha.
  // 0: `field` alone. Binary, the 4 bytes of that value (PCL's float rgb
  // is the same bits); text, the value as an unsigned integer, as PCL
  // writes rgb in ascii.
  int packed = 0;
  std::array<std::size_t, 4> packed_fields{};
};

struct RecordLayout {
  bool normals = false;           // the block must then carry normals
  bool double_precision = false;  // doubles instead of floats
  std::vector<AttributeColumn> attributes;
  // Text only: coordinates with this many decimals (the input's grid, a
  // LAS scale of 10^-d); -1, the shortest form that reads back exactly.
  int coordinate_decimals = -1;
};

// Throws InvalidArgument naming `path` for attribute names a writer is
// given that are not unique (check_unique_names) or would break a header
// line: empty, or with a space, a comma, a semicolon or a control
// character.
void check_header_names(const std::vector<AttributeField>& fields, const std::string& path);

// The columns that write every field of `fields` as it is, in order.
std::vector<AttributeColumn> plain_columns(const std::vector<AttributeField>& fields);

// Bytes of one binary record.
std::size_t binary_record_size(const RecordLayout& layout);

// Appends one record per point of `block` to `out`.
void append_binary_records(std::vector<char>& out, const PointBlock& block,
                           const RecordLayout& layout, bool big_endian);
// One line per point, values separated by `separator`.
void append_text_records(std::vector<char>& out, const PointBlock& block,
                         const RecordLayout& layout, char separator);

}  // namespace sspc::io
