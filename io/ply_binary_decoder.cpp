// Binary PLY records. Vertex elements without list properties have a fixed
// record size and are read in large chunks and converted in a tight loop;
// the common all-float or all-double layouts get a loop specialised on the
// types. Attributes keep their PLY type, so each is copied column by column
// as it is (byte-swapped from big endian), never through double. Records
// with lists are walked one value at a time.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/ply_vertex_decoder.hpp"
#include "io/text_fields.hpp"

namespace sspc::io {
namespace {

constexpr std::size_t kChunkBytes = std::size_t{4} << 20;

template <bool kBig>
double load_as_double(PlyType type, const std::uint8_t* p) {
  switch (type) {
    case PlyType::Int8: return static_cast<std::int8_t>(p[0]);
    case PlyType::UInt8: return p[0];
    case PlyType::Int16: return load<std::int16_t, kBig>(p);
    case PlyType::UInt16: return load<std::uint16_t, kBig>(p);
    case PlyType::Int32: return load<std::int32_t, kBig>(p);
    case PlyType::UInt32: return load<std::uint32_t, kBig>(p);
    case PlyType::Float32: return load<float, kBig>(p);
    case PlyType::Float64: return load<double, kBig>(p);
  }
  return 0;
}

double load_as_double(PlyType type, const std::uint8_t* p, bool big) {
  return big ? load_as_double<true>(type, p) : load_as_double<false>(type, p);
}

// Layout of a fixed-size vertex record: offset and type of each field.
struct FixedLayout {
  std::size_t record_size = 0;
  std::array<std::size_t, 6> offset{};
  std::array<PlyType, 6> type{};
  int fields = 3;  // 3, or 6 with normals
};

using ConvertFn = void (*)(const FixedLayout&, const std::uint8_t*, std::size_t,
                           double*, float*);

template <class C, class N, bool kBig>
void convert_typed(const FixedLayout& l, const std::uint8_t* rec, std::size_t n,
                   double* xyz, float* normals) {
  const std::size_t stride = l.record_size;
  for (std::size_t i = 0; i < n; ++i, rec += stride) {
    xyz[3 * i + 0] = static_cast<double>(load<C, kBig>(rec + l.offset[0]));
    xyz[3 * i + 1] = static_cast<double>(load<C, kBig>(rec + l.offset[1]));
    xyz[3 * i + 2] = static_cast<double>(load<C, kBig>(rec + l.offset[2]));
    if constexpr (!std::is_void_v<N>) {
      normals[3 * i + 0] = static_cast<float>(load<N, kBig>(rec + l.offset[3]));
      normals[3 * i + 1] = static_cast<float>(load<N, kBig>(rec + l.offset[4]));
      normals[3 * i + 2] = static_cast<float>(load<N, kBig>(rec + l.offset[5]));
    }
  }
}

template <bool kBig>
void convert_generic(const FixedLayout& l, const std::uint8_t* rec,
                     std::size_t n, double* xyz, float* normals) {
  for (std::size_t i = 0; i < n; ++i, rec += l.record_size) {
    for (int k = 0; k < 3; ++k) {
      xyz[3 * i + k] = load_as_double<kBig>(l.type[k], rec + l.offset[k]);
    }
    for (int k = 3; k < l.fields; ++k) {
      normals[3 * i + k - 3] = static_cast<float>(
          load_as_double<kBig>(l.type[k], rec + l.offset[k]));
    }
  }
}

bool same_type(const FixedLayout& l, int from, int to, PlyType type) {
  for (int k = from; k < to; ++k) {
    if (l.type[k] != type) return false;
  }
  return true;
}

template <class C, bool kBig>
ConvertFn pick_with_coords(const FixedLayout& l) {
  if (l.fields == 3) return &convert_typed<C, void, kBig>;
  if (same_type(l, 3, 6, PlyType::Float32)) return &convert_typed<C, float, kBig>;
  if (same_type(l, 3, 6, PlyType::Float64)) return &convert_typed<C, double, kBig>;
  return &convert_generic<kBig>;
}

template <bool kBig>
ConvertFn pick_convert(const FixedLayout& l) {
  if (same_type(l, 0, 3, PlyType::Float32)) return pick_with_coords<float, kBig>(l);
  if (same_type(l, 0, 3, PlyType::Float64)) return pick_with_coords<double, kBig>(l);
  return &convert_generic<kBig>;
}

// Copies one attribute of n records, `stride` bytes apart, into its
// little-endian column. Returns the index of the first value that is NaN or
// infinite (the copy stops there), or n.
using CopyFn = std::size_t (*)(const std::uint8_t*, std::size_t, std::size_t,
                               std::uint8_t*);

template <class T, bool kBig>
std::size_t copy_column(const std::uint8_t* rec, std::size_t stride,
                        std::size_t n, std::uint8_t* column) {
  for (std::size_t i = 0; i < n; ++i, rec += stride, column += sizeof(T)) {
    const T value = load<T, kBig>(rec);
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) return i;
    }
    store_le<T>(column, value);
  }
  return n;
}

template <bool kBig>
CopyFn pick_copy(PlyType type) {
  switch (type) {
    case PlyType::Int8: return &copy_column<std::int8_t, kBig>;
    case PlyType::UInt8: return &copy_column<std::uint8_t, kBig>;
    case PlyType::Int16: return &copy_column<std::int16_t, kBig>;
    case PlyType::UInt16: return &copy_column<std::uint16_t, kBig>;
    case PlyType::Int32: return &copy_column<std::int32_t, kBig>;
    case PlyType::UInt32: return &copy_column<std::uint32_t, kBig>;
    case PlyType::Float32: return &copy_column<float, kBig>;
    case PlyType::Float64: return &copy_column<double, kBig>;
  }
  return nullptr;
}

// Stores a value read as a double back in its own PLY type, which holds it
// exactly: every PLY type is exact in a double.
void store_exact(PlyType type, double value, std::uint8_t* out) {
  switch (type) {
    case PlyType::Int8: store_le<std::int8_t>(out, static_cast<std::int8_t>(value)); break;
    case PlyType::UInt8: store_le<std::uint8_t>(out, static_cast<std::uint8_t>(value)); break;
    case PlyType::Int16: store_le<std::int16_t>(out, static_cast<std::int16_t>(value)); break;
    case PlyType::UInt16: store_le<std::uint16_t>(out, static_cast<std::uint16_t>(value)); break;
    case PlyType::Int32: store_le<std::int32_t>(out, static_cast<std::int32_t>(value)); break;
    case PlyType::UInt32: store_le<std::uint32_t>(out, static_cast<std::uint32_t>(value)); break;
    case PlyType::Float32: store_le<float>(out, static_cast<float>(value)); break;
    case PlyType::Float64: store_le<double>(out, value); break;
  }
}

// Throws the error of check_value for a value that cannot be an
// attribute.
[[noreturn]] void throw_bad_value(const SequentialReader& in, const AttributeField& field,
                                  double value, std::uint64_t index) {
  check_value(field, value, vertex_position(in, index));
  throw Error(ErrorCode::Internal, vertex_position(in, index) + ": attribute \"" +
                                       field.name + "\" was refused without a reason");
}

[[noreturn]] void throw_short_vertices(const SequentialReader& in,
                                       std::uint64_t read, std::uint64_t count) {
  throw Error(ErrorCode::Truncated,
              in.name() + ": byte offset " + std::to_string(in.position()) +
                  ": file ends after " + std::to_string(read) + " of " +
                  std::to_string(count) + " vertices");
}

class FixedVertexDecoder final : public VertexDecoder {
 public:
  FixedVertexDecoder(const PlyElement& vertex, const VertexFields& fields,
                     bool big)
      : count_(vertex.count) {
    std::vector<std::size_t> offsets;
    std::size_t offset = 0;
    for (const PlyProperty& p : vertex.properties) {
      offsets.push_back(offset);
      offset += ply_type_size(p.type);
    }
    layout_.record_size = offset;
    layout_.fields = fields.has_normals ? 6 : 3;
    for (int k = 0; k < layout_.fields; ++k) {
      layout_.offset[k] = offsets[fields.property[k]];
      layout_.type[k] = vertex.properties[fields.property[k]].type;
    }
    convert_ = big ? pick_convert<true>(layout_) : pick_convert<false>(layout_);
    for (std::size_t j = 0; j < fields.attributes.size(); ++j) {
      const std::size_t p = fields.attribute_property[j];
      const PlyType type = vertex.properties[p].type;
      attributes_.push_back({offsets[p], ply_type_size(type), type,
                             big ? pick_copy<true>(type) : pick_copy<false>(type)});
    }
    big_ = big;
  }

  std::size_t decode(SequentialReader& in, std::uint64_t first, std::size_t n,
                     double* xyz, float* normals, AttributeTable& attributes) override {
    const std::size_t per_chunk =
        std::max<std::size_t>(1, kChunkBytes / layout_.record_size);
    std::size_t done = 0;
    while (done < n) {
      const std::size_t take = std::min(per_chunk, n - done);
      chunk_.resize(take * layout_.record_size);
      const std::size_t got = in.read(chunk_);
      if (got != chunk_.size()) {
        throw_short_vertices(in, first + done + got / layout_.record_size,
                             count_);
      }
      convert_(layout_, chunk_.data(), take, xyz + 3 * done,
               normals ? normals + 3 * done : nullptr);
      copy_attributes(in, first + done, take, done, xyz + 3 * done, attributes);
      done += take;
    }
    return n;
  }

 private:
  struct AttributeSlot {
    std::size_t offset;  // in the record
    std::size_t size;
    PlyType type;
    CopyFn copy;
  };

  // Records [0, take) of the chunk into rows [row, row + take); `xyz` holds
  // their coordinates.
  void copy_attributes(const SequentialReader& in, std::uint64_t first, std::size_t take,
                       std::size_t row, const double* xyz, AttributeTable& attributes) const {
    const std::size_t stride = layout_.record_size;
    for (std::size_t j = 0; j < attributes_.size(); ++j) {
      const AttributeSlot& a = attributes_[j];
      const std::uint8_t* rec = chunk_.data() + a.offset;
      std::uint8_t* column = attributes.column(j).data() + row * a.size;
      for (std::size_t i = 0; i < take;) {
        i += a.copy(rec + i * stride, stride, take - i, column + i * a.size);
        if (i == take) break;
        // A point without a finite position is dropped before coding: its
        // value is not refused but zeroed (see parse_attribute_token).
        if (!finite_point(xyz + 3 * i)) {
          std::fill_n(column + i * a.size, a.size, std::uint8_t{0});
          ++i;
          continue;
        }
        throw_bad_value(in, attributes.fields()[j], load_as_double(a.type, rec + i * stride, big_),
                        first + i);
      }
    }
  }

  std::uint64_t count_;
  FixedLayout layout_;
  ConvertFn convert_ = nullptr;
  std::vector<AttributeSlot> attributes_;
  bool big_ = false;
  std::vector<std::uint8_t> chunk_;
};

// Reads one record with lists; stores each scalar in `scalars` when given.
// Returns false when the input ends inside the record.
bool walk_record(SequentialReader& in, const PlyElement& element, bool big,
                 std::vector<double>* scalars) {
  std::uint8_t bytes[8];
  for (std::size_t p = 0; p < element.properties.size(); ++p) {
    const PlyProperty& property = element.properties[p];
    const PlyType first = property.is_list ? property.count_type : property.type;
    const std::size_t size = ply_type_size(first);
    if (in.read({bytes, size}) != size) return false;
    const double value = load_as_double(first, bytes, big);
    if (!property.is_list) {
      if (scalars) (*scalars)[p] = value;
      continue;
    }
    if (value < 0) {
      throw Error(ErrorCode::Corrupted,
                  in.name() + ": byte offset " +
                      std::to_string(in.position() - size) +
                      ": negative list length in element " + element.name);
    }
    const auto items = static_cast<std::uint64_t>(value);
    const std::uint64_t skip = items * ply_type_size(property.type);
    if (in.skip(skip) != skip) return false;
  }
  return true;
}

class ListVertexDecoder final : public VertexDecoder {
 public:
  ListVertexDecoder(const PlyElement& vertex, const VertexFields& fields,
                    bool big)
      : vertex_(vertex), fields_(fields), big_(big),
        scalars_(vertex.properties.size()) {}

  std::size_t decode(SequentialReader& in, std::uint64_t first, std::size_t n,
                     double* xyz, float* normals, AttributeTable& attributes) override {
    for (std::size_t i = 0; i < n; ++i) {
      if (!walk_record(in, vertex_, big_, &scalars_)) {
        throw_short_vertices(in, first + i, vertex_.count);
      }
      for (int k = 0; k < 3; ++k) xyz[3 * i + k] = scalars_[fields_.property[k]];
      for (std::size_t j = 0; j < fields_.attributes.size(); ++j) {
        const std::size_t p = fields_.attribute_property[j];
        double value = scalars_[p];
        if (!std::isfinite(value)) {
          if (finite_point(xyz + 3 * i)) throw_bad_value(in, fields_.attributes[j], value, first + i);
          value = 0;  // as in FixedVertexDecoder
        }
        const PlyType type = vertex_.properties[p].type;
        store_exact(type, value, attributes.column(j).data() + i * ply_type_size(type));
      }
      if (!normals) continue;
      for (int k = 0; k < 3; ++k) {
        normals[3 * i + k] = static_cast<float>(scalars_[fields_.property[3 + k]]);
      }
    }
    return n;
  }

 private:
  const PlyElement& vertex_;
  VertexFields fields_;
  bool big_;
  std::vector<double> scalars_;
};

}  // namespace

std::unique_ptr<VertexDecoder> make_binary_vertex_decoder(
    const PlyHeader& header, const VertexFields& fields) {
  const PlyElement& vertex = header.elements[header.vertex_element];
  const bool big = header.format == PlyFormat::BinaryBigEndian;
  if (vertex.has_lists()) {
    return std::make_unique<ListVertexDecoder>(vertex, fields, big);
  }
  return std::make_unique<FixedVertexDecoder>(vertex, fields, big);
}

void skip_binary_element(SequentialReader& in, const PlyElement& element,
                         bool big_endian) {
  const auto truncated = [&](std::uint64_t read) {
    throw Error(ErrorCode::Truncated,
                in.name() + ": byte offset " + std::to_string(in.position()) +
                    ": file ends after " + std::to_string(read) + " of " +
                    std::to_string(element.count) + " records of element " +
                    element.name);
  };
  if (!element.has_lists()) {
    // The caller has checked count * record size against the file size.
    const std::uint64_t size = element.min_binary_record_size();
    const std::uint64_t bytes = element.count * size;
    const std::uint64_t skipped = in.skip(bytes);
    if (skipped != bytes) truncated(size ? skipped / size : 0);
    return;
  }
  for (std::uint64_t i = 0; i < element.count; ++i) {
    if (!walk_record(in, element, big_endian, nullptr)) truncated(i);
  }
}

}  // namespace sspc::io
