#include "tools/output_guard.hpp"

#include <filesystem>
#include <system_error>

#include "error/error.hpp"

namespace sspc::tools {

void check_output_path(const std::string& input, const std::string& output, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!input.empty() && fs::equivalent(input, output, ec))
    throw Error(ErrorCode::InvalidArgument, output + ": output would overwrite the input");
  if (!force && fs::exists(output, ec))
    throw Error(ErrorCode::InvalidArgument, output + ": exists; use -f to overwrite it");
}

}  // namespace sspc::tools
