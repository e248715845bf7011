#pragma once
// Pieces of the summary lines compress and decompress print on stderr.
#include <cstdint>
#include <string>
#include <vector>

namespace sspc::tools {

// "1 tile", "3 tiles".
std::string count_of(std::uint64_t n, const std::string& word);
// The bytes of the files `paths` name together (0 for one that is gone).
std::uint64_t file_bytes(const std::vector<std::string>& paths);
// "12.3:1", or "-" when there is no output byte to divide by.
std::string ratio_text(std::uint64_t in_bytes, std::uint64_t out_bytes);
// Bits per point.
double bits_per_point(std::uint64_t bytes, std::uint64_t points);
// The --bbox numbers as the user gave them: "x0,y0,z0,x1,y1,z1".
std::string box_text(const std::vector<double>& box);

}  // namespace sspc::tools
