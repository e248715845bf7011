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
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/byte_source.hpp"
#include "io/point_reader.hpp"

namespace sspc::io {

// x0, y0, z0, x1, y1, z1: a closed box the caller wants points of. A COPC
// file then decodes only the chunks of the octree nodes that meet it
// (io/copc_index) and point_count() is their sum; the points of those
// nodes outside the box still come, for the caller to drop. Other files
// ignore it.
using LasRegion = std::array<double, 6>;

// Throws Io when the file cannot be opened;
// Corrupted or VersionUnsupported for a malformed header, records or LAZ
// chunks (naming the chunk);
// Truncated when the file is too short for what the header declares;
// LimitExceeded for coordinate system records over the metadata limit;
// with a region, as CopcIndex::select for a bad COPC hierarchy.
std::unique_ptr<PointReader> open_las_reader(const std::string& path,
                                             const std::optional<LasRegion>& region = std::nullopt);

// The same over any byte source.
std::unique_ptr<PointReader> open_las_reader(std::shared_ptr<const ByteSource> source,
                                             const std::optional<LasRegion>& region = std::nullopt);

std::unique_ptr<PointReader> open_las_reader_from_bytes(
    std::vector<std::uint8_t> bytes, std::string name = "<memory>");

}  // namespace sspc::io
