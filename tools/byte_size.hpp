#pragma once
// Sizes on the command line: a number with an optional K, M, G or T suffix
// (powers of 1024, as memory is counted; "B", "iB" and "iB"-less forms such
// as 512M, 512MB and 512MiB all mean 512 x 2^20 bytes).
#include <cstdint>
#include <string_view>

namespace sspc::tools {

// Throws InvalidArgument quoting the text for anything else, or a size
// over 2^50 bytes.
std::uint64_t parse_byte_size(std::string_view text);

}  // namespace sspc::tools
