#pragma once
// Point counts as people type them: "250000", "64K", "1M", "1.5M", "2G"
// (decimal multipliers, 1K = 1000). The result must be a whole number.
#include <cstdint>
#include <string_view>

namespace sspc::tools {

// Throws sspc::Error(InvalidArgument) naming `text` when it is malformed,
// not a whole number, or outside [1, max_points].
std::uint64_t parse_point_count(std::string_view text, std::uint64_t max_points);

}  // namespace sspc::tools
