#pragma once
// Checks done before any output is written, so that a refused run leaves the
// user's files as they were.
#include <string>

namespace sspc::tools {

// Throws InvalidArgument if `output` exists (and !force) or is `input`.
void check_output_path(const std::string& input, const std::string& output, bool force);

}  // namespace sspc::tools
