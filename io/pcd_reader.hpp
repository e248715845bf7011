#pragma once
// PCD reader: DATA ascii and binary (little-endian), PCD 0.5-0.7. Takes
// the fields x, y, z and, when all three are present, normal_x, normal_y,
// normal_z, of any type (F 4/8, I and U 1/2/4/8), converted to double;
// every other field (rgb, intensity, multi-valued descriptors, "_"
// padding) is skipped. WIDTH x HEIGHT must equal POINTS; organized clouds
// are read row by row. NaN and Inf are passed through. DATA
// binary_compressed is refused (InvalidArgument).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/point_reader.hpp"

namespace sspc::io {

// Throws Io when the file cannot be opened; Corrupted for a malformed
// header or values; Truncated when the file is too short for POINTS;
// InvalidArgument for binary_compressed.
std::unique_ptr<PointReader> open_pcd_reader(const std::string& path);

std::unique_ptr<PointReader> open_pcd_reader_from_bytes(std::vector<std::uint8_t> bytes,
                                                        std::string name = "<memory>");

}  // namespace sspc::io
