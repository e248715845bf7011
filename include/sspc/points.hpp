#pragma once
// Points in memory: coordinates as N x 3 doubles, interleaved (x0 y0 z0 x1
// ...), and per-point attributes as one column of native values each.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sspc {

// The type an attribute's values are stored in. Pinned: the same codes as
// the container's attribute blob (docs/format.md).
enum class ValueType : std::uint8_t {
  U8 = 1, I8 = 2, U16 = 3, I16 = 4, U32 = 5, I32 = 6, U64 = 7, I64 = 8, F32 = 9, F64 = 10,
};
std::size_t value_size(ValueType type);
// "uint8", "int16", "float32", ...
const char* value_type_name(ValueType type);

// A closed box: min <= p <= max on each axis. An infinite side leaves it open.
struct Box {
  std::array<double, 3> min{};
  std::array<double, 3> max{};
};

// One attribute of N points: N values of `type`, native byte order.
struct AttributeColumn {
  std::string name;  // canonical snake_case ("intensity", "red", "gps_time")
  ValueType type = ValueType::F32;
  std::vector<std::uint8_t> values;  // N * value_size(type) bytes
};

// Decoded points.
struct PointCloud {
  std::vector<double> xyz;  // 3 N
  std::vector<AttributeColumn> attributes;
  std::size_t size() const { return xyz.size() / 3; }
};

// Points to compress, read in place (not copied, not owned: they must stay
// alive and unchanged during the call).
struct AttributeView {
  std::string name;  // any spelling; stored under its canonical name
  ValueType type = ValueType::F32;
  const void* values = nullptr;  // `count` contiguous values
};
struct PointsView {
  const double* xyz = nullptr;  // 3 * count, interleaved
  std::size_t count = 0;
  std::vector<AttributeView> attributes;
};

}  // namespace sspc
