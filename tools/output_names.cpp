#include "tools/output_names.hpp"

#include <sys/stat.h>

#include <filesystem>

#include "error/error.hpp"
#include "io/output_target.hpp"
#include "io/point_format.hpp"
#include "io/point_writer.hpp"

namespace sspc::tools {

namespace {

[[noreturn]] void usage(const std::string& message) { throw Error(ErrorCode::InvalidArgument, message); }

// Why an output name cannot be derived from `input`, or empty when it can:
// only one regular file (or a name not there yet, which the reader will
// refuse) has a name to take.
std::string underivable(const std::string& input) {
  if (input.size() > 1 && input[0] == '@') return "a list of inputs";
  struct stat st {};
  if (::stat(input.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return "";
  return S_ISDIR(st.st_mode) ? "a directory" : "a pipe or device";
}

std::string with_extension(const std::string& path, const std::string& extension) {
  return std::filesystem::path(path).replace_extension(extension).string();
}

// Whether the io name `name` writes `format` (las, laz, ply, pcd, xyz, csv).
bool writes_format(const std::string& name, const std::string& format) {
  const std::string ext = io::file_extension(name);
  const io::PointFormat by_name = io::point_format_for_path(name);
  const io::PointFormat wanted = io::point_format_for_path("x." + format);
  return by_name == wanted && (ext == ".laz") == (format == "laz") && (ext == ".csv") == (format == "csv");
}

}  // namespace

std::string container_output_name(const std::string& typed, bool to_stdout,
                                  const std::vector<std::string>& inputs) {
  if (to_stdout) return io::stdout_name();
  if (!typed.empty()) return io::user_output_name(typed);
  if (inputs.size() == 1 && inputs[0] == "-") return io::stdout_name();
  const std::string why = inputs.size() != 1 ? "several inputs" : underivable(inputs[0]);
  if (!why.empty())
    usage("no output name given, and " + why + " has no one name to take it from: give -o OUT.sspc (or -c for stdout)");
  return with_extension(inputs[0], ".sspc");
}

std::string point_output_name(const std::string& typed, bool to_stdout, const std::string& format,
                              const std::string& input) {
  const std::string ext = format.empty() ? "" : "." + format;
  if (to_stdout || typed == "-") return io::stdout_name(ext);
  if (!typed.empty()) {
    const std::string name = io::user_output_name(typed);
    if (!format.empty() && !writes_format(name, format)) {
      if (io::resolve_output(name).kind == io::OutputKind::stream)
        usage(name + ": --format " + format + " cannot reach a pipe or device named without its extension (it " +
              "gets PLY): write to stdout (-o -) or name it with " + ext);
      usage(name + ": --format " + format + " disagrees with the name's extension " + io::file_extension(name) +
            ": drop --format or name the output with " + ext);
    }
    return name;
  }
  if (input == "-") return io::stdout_name(ext);
  if (io::file_extension(input) != ".sspc")
    usage(input + ": no .sspc extension to take off for the output name: give -o OUT (or -c for stdout)");
  return with_extension(input, ext.empty() ? ".ply" : ext);
}

bool binary_points(const std::string& output) { return io::point_format_for_path(output) != io::PointFormat::Xyz; }

}  // namespace sspc::tools
