#pragma once
// XYZ / CSV text reader: one point per line, values separated by
// whitespace, commas or semicolons (the first content line decides: a
// semicolon, else a comma, else whitespace). Blank lines and comment lines
// (starting with # or //) are skipped. Columns: given as an option (3 or
// 6 zero-based indices: x y z [nx ny nz]); else from a header line naming
// x, y, z and optionally nx, ny, nz (or normal_x ...), case-insensitive -
// the first content line when it has fewer than three numbers, or the
// comment just before the first data line (CloudCompare writes
// "//X,Y,Z,Nx,Ny,Nz"); else the first three numeric columns of the first
// data line, without normals. Values are parsed as doubles; nan and inf
// are passed through. The other columns a header line names are
// attributes under their canonical names, float64, or int32 for the
// categorical names (classification, return_number, ...), whose values
// must be whole numbers; a named column that is not a number on the first
// data line holds text (point names) and is left out, as dropped_fields()
// says. Without a header line, or with the columns given, there are no
// attributes. The file is scanned once when opened to count its
// points (count_points; without it, only to its first data line, and reads
// go on to the end of the lines). A share of its lines (read_text_bytes)
// is read as the lines that start in its bytes (io/text_lines.hpp); its
// messages name a line by its byte offset.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/point_reader.hpp"

namespace sspc::io {

// Throws Io when the file cannot be opened; InvalidArgument for a column
// list that is not 3 or 6 indices; Corrupted naming the line for a line
// whose columns are missing or not numbers or whose attribute values cannot
// be stored, a file with no usable columns, or two header columns giving
// the same attribute name.
std::unique_ptr<PointReader> open_xyz_reader(const std::string& path,
                                             const std::vector<std::size_t>& columns = {},
                                             bool count_points = true);

std::unique_ptr<PointReader> open_xyz_reader_from_bytes(
    std::vector<std::uint8_t> bytes, std::string name = "<memory>",
    const std::vector<std::size_t>& columns = {}, bool count_points = true);

}  // namespace sspc::io
