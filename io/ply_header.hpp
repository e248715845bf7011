#pragma once
// The parsed header of a PLY file: its encoding and its elements, each with
// scalar and list properties in file order.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/point_attributes.hpp"
#include "io/sequential_reader.hpp"

namespace sspc::io {

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

enum class PlyType : std::uint8_t {
  Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64
};

std::size_t ply_type_size(PlyType type);
bool ply_type_is_integer(PlyType type);
// Both the classic names (char, uchar, ...) and the sized ones (int8, ...).
std::optional<PlyType> ply_type_from_name(std::string_view name);
// The attribute type that holds a PLY type's values exactly: the same
// width and signedness, so a binary value is copied as it is.
ScalarType ply_scalar_type(PlyType type);

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;  // the item type for a list
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;  // lists only
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;

  bool has_lists() const;
  // Bytes of one binary record; for a list, only its count is included.
  std::uint64_t min_binary_record_size() const;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t vertex_element = 0;  // index into elements
  std::uint64_t data_offset = 0;   // byte offset of the first record
};

// The header is at most this long; a longer one is taken as unterminated.
inline constexpr std::size_t kMaxPlyHeaderSize = std::size_t{1} << 20;

// Reads the header from the start of `in` and leaves `in` at the first
// data byte. Throws Corrupted (or VersionUnsupported for a version other
// than 1.0) naming the file and line.
PlyHeader parse_ply_header(SequentialReader& in);

}  // namespace sspc::io
