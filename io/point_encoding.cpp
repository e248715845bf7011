#include "io/point_encoding.hpp"

#include <cstdint>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/text_fields.hpp"

namespace sspc::io {
namespace {

std::size_t coordinate_bytes(const RecordLayout& layout) {
  return (layout.normals ? 6 : 3) * (layout.double_precision ? sizeof(double) : sizeof(float));
}

std::size_t column_size(const AttributeColumn& c) {
  return c.packed ? 4 : scalar_size(c.type);
}

std::uint32_t packed_colour(const AttributeTable& t, const AttributeColumn& c, std::size_t i) {
  const auto byte = [&](int k) -> std::uint32_t { return t.column(c.packed_fields[k])[i]; };
  const std::uint32_t alpha = c.packed == 4 ? byte(3) : 0xFFu;
  return alpha << 24 | byte(0) << 16 | byte(1) << 8 | byte(2);
}

template <class T, bool kBig>
void put_coordinates(std::uint8_t* p, std::size_t stride, const PointBlock& block, bool normals) {
  for (std::size_t i = 0; i < block.size(); ++i, p += stride) {
    std::uint8_t* q = p;
    for (int k = 0; k < 3; ++k, q += sizeof(T)) {
      store<T, kBig>(q, static_cast<T>(block.xyz[3 * i + k]));
    }
    if (!normals) continue;
    for (int k = 0; k < 3; ++k, q += sizeof(T)) {
      store<T, kBig>(q, static_cast<T>(block.normals[3 * i + k]));
    }
  }
}

// Copies a column of native little-endian values of W bytes into records.
template <class W, bool kBig>
void put_native(std::uint8_t* p, std::size_t stride, const std::uint8_t* column, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i, p += stride, column += sizeof(W)) {
    store<W, kBig>(p, load_le<W>(column));
  }
}

template <bool kBig>
void put_attribute(std::uint8_t* p, std::size_t stride, const AttributeTable& t,
                   const AttributeColumn& c) {
  const std::size_t n = t.size();
  if (c.packed) {
    for (std::size_t i = 0; i < n; ++i, p += stride) store<std::uint32_t, kBig>(p, packed_colour(t, c, i));
    return;
  }
  const ScalarType from = t.fields()[c.field].type;
  if (from != c.type) {
    // A 64-bit integer as a double: the one conversion a format asks for.
    for (std::size_t i = 0; i < n; ++i, p += stride) store<double, kBig>(p, t.get(c.field, i));
    return;
  }
  const std::uint8_t* column = t.column(c.field).data();
  switch (scalar_size(from)) {
    case 1: put_native<std::uint8_t, kBig>(p, stride, column, n); break;
    case 2: put_native<std::uint16_t, kBig>(p, stride, column, n); break;
    case 4: put_native<std::uint32_t, kBig>(p, stride, column, n); break;
    default: put_native<std::uint64_t, kBig>(p, stride, column, n); break;
  }
}

template <bool kBig>
void append_binary(std::vector<char>& out, const PointBlock& block, const RecordLayout& layout) {
  const std::size_t stride = binary_record_size(layout);
  const std::size_t start = out.size();
  out.resize(start + block.size() * stride);
  auto* p = reinterpret_cast<std::uint8_t*>(out.data() + start);
  if (layout.double_precision) {
    put_coordinates<double, kBig>(p, stride, block, layout.normals);
  } else {
    put_coordinates<float, kBig>(p, stride, block, layout.normals);
  }
  std::size_t offset = coordinate_bytes(layout);
  for (const AttributeColumn& c : layout.attributes) {
    put_attribute<kBig>(p + offset, stride, block.attributes, c);
    offset += column_size(c);
  }
}

// Appends value i of column c exactly: integers as integers, floats in the
// shortest form that reads back to the same float or double.
void append_attribute_text(std::vector<char>& out, const AttributeTable& t,
                           const AttributeColumn& c, std::size_t i, char separator) {
  if (c.packed) {
    append_number(out, packed_colour(t, c, i), separator);
    return;
  }
  const ScalarType from = t.fields()[c.field].type;
  if (from != c.type) {
    append_number(out, t.get(c.field, i), separator);
    return;
  }
  const std::uint8_t* p = t.column(c.field).data() + i * scalar_size(from);
  switch (from) {
    case ScalarType::U8: append_number(out, static_cast<unsigned>(p[0]), separator); break;
    case ScalarType::I8: append_number(out, static_cast<int>(static_cast<std::int8_t>(p[0])), separator); break;
    case ScalarType::U16: append_number(out, load_le<std::uint16_t>(p), separator); break;
    case ScalarType::I16: append_number(out, load_le<std::int16_t>(p), separator); break;
    case ScalarType::U32: append_number(out, load_le<std::uint32_t>(p), separator); break;
    case ScalarType::I32: append_number(out, load_le<std::int32_t>(p), separator); break;
    case ScalarType::U64: append_number(out, load_le<std::uint64_t>(p), separator); break;
    case ScalarType::I64: append_number(out, load_le<std::int64_t>(p), separator); break;
    case ScalarType::F32: append_number(out, load_le<float>(p), separator); break;
    case ScalarType::F64: append_number(out, load_le<double>(p), separator); break;
  }
}

template <class T>
void append_text(std::vector<char>& out, const PointBlock& block, const RecordLayout& layout,
                 char separator) {
  for (std::size_t i = 0; i < block.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (layout.coordinate_decimals >= 0)
        append_fixed(out, block.xyz[3 * i + k], layout.coordinate_decimals, separator);
      else
        append_number(out, static_cast<T>(block.xyz[3 * i + k]), separator);
    }
    if (layout.normals) {
      for (int k = 0; k < 3; ++k) {
        append_number(out, static_cast<T>(block.normals[3 * i + k]), separator);
      }
    }
    for (const AttributeColumn& c : layout.attributes) {
      append_attribute_text(out, block.attributes, c, i, separator);
    }
    out.back() = '\n';
  }
}

}  // namespace

void check_header_names(const std::vector<AttributeField>& fields, const std::string& path) {
  try {
    check_unique_names(fields, path);
  } catch (const Error& e) {
    // The names come from the caller, not from a file.
    throw Error(ErrorCode::InvalidArgument, e.what());
  }
  for (const AttributeField& f : fields) {
    bool ok = !f.name.empty();
    for (const char c : f.name) {
      if (static_cast<unsigned char>(c) <= ' ' || c == ',' || c == ';' || c == 0x7f) ok = false;
    }
    if (!ok) {
      throw Error(ErrorCode::InvalidArgument,
                  path + ": attribute name \"" + f.name + "\" cannot be written in a header");
    }
  }
}

std::vector<AttributeColumn> plain_columns(const std::vector<AttributeField>& fields) {
  std::vector<AttributeColumn> columns;
  for (std::size_t j = 0; j < fields.size(); ++j) {
    AttributeColumn c;
    c.field = j;
    c.type = fields[j].type;
    columns.push_back(c);
  }
  return columns;
}

std::size_t binary_record_size(const RecordLayout& layout) {
  std::size_t size = coordinate_bytes(layout);
  for (const AttributeColumn& c : layout.attributes) size += column_size(c);
  return size;
}

void append_binary_records(std::vector<char>& out, const PointBlock& block,
                           const RecordLayout& layout, bool big_endian) {
  if (big_endian) {
    append_binary<true>(out, block, layout);
  } else {
    append_binary<false>(out, block, layout);
  }
}

void append_text_records(std::vector<char>& out, const PointBlock& block,
                         const RecordLayout& layout, char separator) {
  if (layout.double_precision) {
    append_text<double>(out, block, layout, separator);
  } else {
    append_text<float>(out, block, layout, separator);
  }
}

}  // namespace sspc::io
