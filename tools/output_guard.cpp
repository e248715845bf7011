#include "tools/output_guard.hpp"

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "error/error.hpp"
#include "io/output_target.hpp"
#include "io/point_format.hpp"

namespace sspc::tools {

void check_output(const std::string& output, bool force, bool binary) {
  const io::OutputTarget target = io::resolve_output(output);
  const std::string label = io::output_label(output);
  if (target.kind == io::OutputKind::stream) {
    if (binary && target.terminal && !force)
      throw Error(ErrorCode::InvalidArgument,
                  label + ": is a terminal, and the output is binary; redirect it (> FILE, | COMMAND) or give -f");
    return;
  }
  if (target.exists && !force) {
    const std::string link = target.path != output ? " (a link to " + target.path + ")" : "";
    throw Error(ErrorCode::InvalidArgument, output + link + ": exists; use -f to overwrite it");
  }
}

void check_not_input(const std::string& input, const std::string& output) {
  const io::OutputTarget target = io::resolve_output(output);
  if (target.kind != io::OutputKind::file || input.empty()) return;
  std::error_code ec;
  if (std::filesystem::equivalent(input, target.path, ec))
    throw Error(ErrorCode::InvalidArgument, output + ": output would overwrite the input");
}

void check_output_path(const std::string& input, const std::string& output, bool force) {
  check_not_input(input, output);
  check_output(output, force, true);
}

void warn_unless_container_name(const std::string& output) {
  if (io::resolve_output(output).kind != io::OutputKind::file) return;
  const std::string ext = io::file_extension(output);
  if (ext == ".sspc") return;
  const std::string says = ext.empty() ? "has no extension" : "says " + ext;
  std::fprintf(stderr, "sspc: warning: %s: an .sspc container is written there, but the name %s\n", output.c_str(),
               says.c_str());
}

}  // namespace sspc::tools
