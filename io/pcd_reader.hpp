#pragma once
// PCD reader: DATA ascii and binary (little-endian), PCD 0.5-0.7. Takes
// the fields x, y, z and, when all three are present, normal_x, normal_y,
// normal_z, of any type (F 4/8, I and U 1/2/4/8), converted to double.
// Every other single-valued field is an attribute of its own type under
// its canonical name (intensity, curvature, label -> classification, ...),
// except PCL's packed rgb and rgba (SIZE 4), which give red, green, blue
// (uint8) and for rgba alpha. Multi-valued fields (descriptors) are
// skipped and listed by dropped_fields(); "_" padding is skipped.
// WIDTH x HEIGHT must equal POINTS; organized clouds are read row by row.
// NaN and Inf coordinates are passed through; a NaN or infinite attribute
// of a point with a finite position is refused (Corrupted), of one
// without it is read as 0. DATA binary_compressed is refused
// (InvalidArgument).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/point_reader.hpp"

namespace sspc::io {

// Throws Io when the file cannot be opened; Corrupted for a malformed
// header or values; Truncated when the file is too short for POINTS;
// InvalidArgument for binary_compressed; Corrupted also for two fields
// giving the same attribute name.
std::unique_ptr<PointReader> open_pcd_reader(const std::string& path);

std::unique_ptr<PointReader> open_pcd_reader_from_bytes(std::vector<std::uint8_t> bytes,
                                                        std::string name = "<memory>");

}  // namespace sspc::io
