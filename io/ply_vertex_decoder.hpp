#pragma once
// Internal to the PLY reader: decoding of vertex records and skipping of the
// elements that precede the vertex element, one implementation per encoding.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "io/ply_header.hpp"
#include "io/sequential_reader.hpp"

namespace sspc::io {

// Which vertex properties hold x, y, z and (when has_normals) nx, ny, nz.
struct VertexFields {
  std::array<std::size_t, 6> property{};  // indices into the vertex properties
  bool has_normals = false;
};

VertexFields find_vertex_fields(const PlyElement& vertex);

class VertexDecoder {
 public:
  virtual ~VertexDecoder() = default;
  // Decodes the next n vertex records into xyz (3n values) and, when the
  // fields have normals, normals (3n values). `first` is the index of the
  // first record, for messages. Throws Truncated or Corrupted.
  virtual void decode(SequentialReader& in, std::uint64_t first, std::size_t n,
                      double* xyz, float* normals) = 0;
};

std::unique_ptr<VertexDecoder> make_ascii_vertex_decoder(
    const PlyHeader& header, const VertexFields& fields);
std::unique_ptr<VertexDecoder> make_binary_vertex_decoder(
    const PlyHeader& header, const VertexFields& fields);

// Moves `in` past every record of `element`.
void skip_ascii_element(SequentialReader& in, const PlyElement& element);
void skip_binary_element(SequentialReader& in, const PlyElement& element,
                         bool big_endian);

}  // namespace sspc::io
