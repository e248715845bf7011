#pragma once
// Internal to the PLY reader: decoding of vertex records and skipping of the
// elements that precede the vertex element, one implementation per encoding.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/ply_header.hpp"
#include "io/point_attributes.hpp"
#include "io/sequential_reader.hpp"

namespace sspc::io {

// What messages call the vertex records.
inline constexpr const char* kVertexNoun = "vertices";

// Which vertex properties hold x, y, z, (when has_normals) nx, ny, nz and
// the attributes, and which the reader leaves out.
struct VertexFields {
  std::array<std::size_t, 6> property{};  // indices into the vertex properties
  bool has_normals = false;
  // Every numeric scalar property but the coordinates and normals, in file
  // order: attribute_property[j] holds attributes[j].
  std::vector<std::size_t> attribute_property;
  std::vector<AttributeField> attributes;
  // Lists, and nx ny nz when not all three are present, as the user is told.
  std::vector<std::string> dropped;
};

// Throws Corrupted naming `name` (the file) when two properties give
// the same attribute name ("intensity" and "Intensity", "red" and
// "diffuse_red").
VertexFields find_vertex_fields(const PlyElement& vertex, const std::string& name);

class VertexDecoder {
 public:
  virtual ~VertexDecoder() = default;
  // Decodes the next n vertex records into xyz (3n values), when the fields
  // have normals normals (3n values), and rows [0, n) of `attributes`
  // (sized to n, with the fields' attributes). `first` is the index of the
  // first record, for messages. Returns n, or (after read_to_end_of_lines)
  // fewer at the end of the input. Throws Truncated or Corrupted, and
  // Corrupted (check_value) for an attribute value that is NaN or
  // infinite.
  virtual std::size_t decode(SequentialReader& in, std::uint64_t first, std::size_t n,
                             double* xyz, float* normals, AttributeTable& attributes) = 0;
  // Ascii: the input is a share of the vertex lines (io/text_lines.hpp),
  // which ends where they do; messages name a line by its byte offset.
  void read_to_end_of_lines() { to_end_of_lines_ = true; }

 protected:
  bool to_end_of_lines_ = false;
};

std::unique_ptr<VertexDecoder> make_ascii_vertex_decoder(
    const PlyHeader& header, const VertexFields& fields);
std::unique_ptr<VertexDecoder> make_binary_vertex_decoder(
    const PlyHeader& header, const VertexFields& fields);

// "file: vertex 12", where attribute errors are reported.
std::string vertex_position(const SequentialReader& in, std::uint64_t index);

// Moves `in` past every record of `element`.
void skip_ascii_element(SequentialReader& in, const PlyElement& element);
void skip_binary_element(SequentialReader& in, const PlyElement& element,
                         bool big_endian);

}  // namespace sspc::io
