#pragma once
// LAS 1.0-1.4 reader, and LAZ (LASzip-compressed LAS, decoded by
// io/laz, chunks in parallel): point formats 0..10. Coordinates are
// X * scale + offset in doubles, so geographic coordinates keep their full
// precision. Every field of the point format and the extra bytes (as the
// extra-bytes record describes them) are attributes (io/las_point_fields);
// wave packets are left out and reported by dropped_fields(). The legacy
// and the 1.4 64-bit point counts, the offset to the point data, VLRs and
// EVLRs are honoured; the coordinate system records and the extra-bytes
// description (is_kept_record) are kept verbatim in metadata().las. LAS has
// no normals.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/point_reader.hpp"

namespace sspc::io {

// Throws Io when the file cannot be opened;
// Corrupted or VersionUnsupported for a malformed header, records or LAZ
// chunks (naming the chunk);
// Truncated when the file is too short for what the header declares;
// LimitExceeded for coordinate system records over the metadata limit.
std::unique_ptr<PointReader> open_las_reader(const std::string& path);

std::unique_ptr<PointReader> open_las_reader_from_bytes(
    std::vector<std::uint8_t> bytes, std::string name = "<memory>");

}  // namespace sspc::io
