// sspc convert IN OUT [--format F] [--bbox x0,y0,z0,x1,y1,z1] [--attributes ...] [--columns ...]
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "error/error.hpp"
#include "streaming/converter.hpp"
#include "tools/command.hpp"
#include "io/output_target.hpp"
#include "tools/input_spool.hpp"
#include "tools/output_guard.hpp"
#include "tools/output_names.hpp"
#include "tools/progress_meter.hpp"
#include "tools/query_box.hpp"

namespace sspc::tools {

namespace {

struct ConvertArgs {
  streaming::ConvertOptions job;
  std::string output, format;  // as typed
  std::vector<double> bbox;
  std::string attributes, columns;
  bool force = false, quiet = false, progress = false;
};

int run_convert(ConvertArgs& a) {
  const std::string input = a.job.input;
  const std::string output = point_output_name(a.output, false, a.format, input);
  check_output(output, a.force, binary_points(output));
  a.job.output = output;
  if (!a.bbox.empty()) a.job.box = query_box(a.bbox);
  if (!a.attributes.empty()) a.job.attributes = io::parse_attribute_selection(a.attributes);
  if (!a.columns.empty()) a.job.xyz_columns = io::parse_column_list(a.columns);
  InputSpool spool(scratch_directory("", output));
  a.job.input = spool.readable(input);
  return with_user_names(spool, [&] {
    check_not_input(a.job.input, output);
    streaming::ConversionReport r;
    {
      ProgressMeter meter(ProgressMeter::mode_for(a.progress, a.quiet));
      a.job.progress = meter.sink();
      r = streaming::convert_file(a.job);
    }
    if (a.quiet) return 0;
    const std::string label = io::output_label(output);
    for (const std::string& n : r.notes) std::fprintf(stderr, "sspc: warning: %s: %s\n", label.c_str(), n.c_str());
    for (const std::string& d : r.dropped_fields)
      std::fprintf(stderr, "sspc: warning: %s: not kept: %s\n", spool.user_name(a.job.input).c_str(), d.c_str());
    std::fprintf(stderr, "sspc: %llu of %llu points with %zu attributes to %s, %.2f s\n",
                 static_cast<unsigned long long>(r.points_out), static_cast<unsigned long long>(r.points_in),
                 r.attributes.size(), label.c_str(), r.seconds);
    return 0;
  });
}

}  // namespace

CommandRunner add_convert_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("convert", "Convert a point cloud between PLY, LAS, PCD and XYZ, keeping every attribute");
  auto a = std::make_shared<ConvertArgs>();
  sub->add_option("IN", a->job.input, "Input cloud (format detected from the content), - for stdin")->required();
  sub->add_option("OUT", a->output, "Output cloud, - for stdout; the extension picks the format")->required();
  sub->add_option("--format", a->format, "Format of stdout (default ply); a named output's extension must agree")
      ->check(CLI::IsMember({"ply", "las", "laz", "pcd", "xyz", "csv"}));
  sub->add_option("--bbox", a->bbox, "Only the points inside x0,y0,z0,x1,y1,z1; -inf or inf leaves a side open")->delimiter(',')->expected(6);
  sub->add_option("--attributes", a->attributes, "Attributes to keep: all (default), none, or names");
  sub->add_option("--columns", a->columns,
                  "XYZ input: zero-based columns of x,y,z or x,y,z,nx,ny,nz (default: from the header line, "
                  "else the first three numbers)");
  sub->add_flag("--progress", a->progress, "Report progress on stderr even when it is not a terminal");
  sub->add_flag("-f,--force", a->force, "Overwrite an existing output");
  sub->add_flag("-q,--quiet", a->quiet, "No progress and no summary on stderr");
  return [a] { return run_convert(*a); };
}

}  // namespace sspc::tools
