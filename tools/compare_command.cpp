// `sspc compare REF TEST`: distortion of TEST against the reference REF, as
// a table or as one JSON object.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "tools/cloud_comparison.hpp"
#include "tools/command.hpp"
#include "tools/json_writer.hpp"

namespace sspc::tools {

namespace {

struct CompareOptions {
  std::string ref_path;
  std::string test_path;
  bool json = false;
  double peak = 0;
  double threshold = 0;
  CLI::Option* peak_option = nullptr;
  CLI::Option* threshold_option = nullptr;
};

int run_compare(const CompareOptions& options) {
  engine::MetricsOptions metrics_options;
  if (options.peak_option->count() > 0) metrics_options.peak = options.peak;
  if (options.threshold_option->count() > 0) metrics_options.threshold = options.threshold;
  const FileComparison comparison = compare_files(options.ref_path, options.test_path, metrics_options);
  if (options.json)
    std::printf("%s\n", comparison_json(comparison).c_str());
  else
    print_comparison(comparison);
  return 0;
}

}  // namespace

CommandRunner add_compare_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "compare", "Distortion of TEST against the reference REF (MPEG D1/D2, PSNR, Hausdorff; "
      "attribute PSNR and agreement)");
  auto options = std::make_shared<CompareOptions>();
  sub->add_option("REF", options->ref_path, "Reference cloud (PLY, LAS, PCD or XYZ)")->required();
  sub->add_option("TEST", options->test_path, "Cloud to measure (PLY, LAS, PCD or XYZ)")->required();
  sub->add_flag("--json", options->json, "Print one JSON object instead of the table");
  options->peak_option = sub->add_option(
      "--peak", options->peak, "PSNR peak (default: largest side of the reference bounding box)");
  options->threshold_option = sub->add_option(
      "--threshold", options->threshold,
      "Distance for the shares of badly reproduced points (default: median reference spacing)");
  return [options] { return run_compare(*options); };
}

}  // namespace sspc::tools
