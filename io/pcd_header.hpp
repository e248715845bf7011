#pragma once
// The header of a PCD (Point Cloud Library) file, versions 0.5 to 0.7:
// FIELDS with their SIZE, TYPE and COUNT, WIDTH x HEIGHT points, and the
// DATA encoding. Values are little-endian in binary data.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/sequential_reader.hpp"

namespace sspc::io {

enum class PcdData { Ascii, Binary, BinaryCompressed };

struct PcdField {
  std::string name;
  char type = 'F';        // F float, I signed, U unsigned
  std::size_t size = 4;   // bytes of one value: 1, 2, 4 or 8 (F: 4 or 8)
  std::size_t count = 1;  // values in the field
  std::size_t offset = 0;  // byte offset in a binary record
  std::size_t first_value = 0;  // index of its first value in an ascii line
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0;
  std::uint64_t height = 1;
  std::uint64_t points = 0;  // width * height
  PcdData data = PcdData::Ascii;
  std::size_t record_size = 0;  // bytes of a binary record
  std::size_t value_count = 0;  // values on an ascii line
  std::uint64_t data_offset = 0;  // first byte after the DATA line

  // Index into fields of the field named `name` with one value.
  std::optional<std::size_t> find(const std::string& name) const;
};

inline constexpr std::size_t kMaxPcdHeaderSize = std::size_t{1} << 20;
// COUNT of one field at most this many values.
inline constexpr std::size_t kMaxPcdFieldCount = std::size_t{1} << 16;

// Reads the header from the start of `in` and leaves `in` at the first data
// byte. Checks that FIELDS, SIZE, TYPE and COUNT agree, that x, y and z are
// present as single values, and that POINTS is WIDTH * HEIGHT. Throws
// Corrupted naming the file and line.
PcdHeader parse_pcd_header(SequentialReader& in);

}  // namespace sspc::io
