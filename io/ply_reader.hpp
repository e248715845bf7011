#pragma once
// PLY reader: ascii, binary_little_endian and binary_big_endian 1.0. Takes
// x, y, z (any numeric type, converted to double) and, when all three are
// present, nx, ny, nz from the `vertex` element; every other scalar vertex
// property is an attribute of its own type under its canonical name
// (canonical_attribute_name), in file order. Vertex list properties are
// skipped and listed by dropped_fields(); other elements are skipped.
// Coordinates and normals are passed through unfiltered (NaN and Inf
// included); an attribute that is NaN or infinite is refused. Ascii records
// are one per line.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/point_reader.hpp"

namespace sspc::io {

// Parses the header and positions the reader at the first vertex. Throws
// sspc::Error: Io when the file cannot be opened; Corrupted for a file that
// is not PLY or whose header is malformed; Truncated when the file is too
// short for the records its header declares, or when two vertex
// properties give the same attribute name (check_unique_names).
std::unique_ptr<PointReader> open_ply_reader(const std::string& path);

// The same over bytes in memory; `name` stands for the file in messages.
std::unique_ptr<PointReader> open_ply_reader_from_bytes(
    std::vector<std::uint8_t> bytes, std::string name = "<memory>");

}  // namespace sspc::io
