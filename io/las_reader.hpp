#pragma once
// LAS 1.0-1.4 reader, uncompressed: point formats 0..10, records longer
// than the standard length (extra bytes) skipped past. Coordinates are
// X * scale + offset in doubles, so geographic coordinates keep their full
// precision. The legacy and the 1.4 64-bit point counts, the offset to the
// point data, VLRs and EVLRs are honoured; the coordinate system records
// (see is_crs_record) are kept verbatim in metadata().las. Every other
// field (intensity, returns, classes, colour, times) is skipped. LAS has no
// normals.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/point_reader.hpp"

namespace sspc::io {

// Throws Io when the file cannot be opened; InvalidArgument for LAZ;
// Corrupted or VersionUnsupported for a malformed header or records;
// Truncated when the file is too short for what the header declares;
// LimitExceeded for coordinate system records over the metadata limit.
std::unique_ptr<PointReader> open_las_reader(const std::string& path);

std::unique_ptr<PointReader> open_las_reader_from_bytes(
    std::vector<std::uint8_t> bytes, std::string name = "<memory>");

}  // namespace sspc::io
