// `sspc compare REF TEST`: distortion of TEST against the reference REF, as
// a table or as one JSON object; with --heatmap also a picture of where
// the reference is badly reproduced.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "tools/cloud_comparison.hpp"
#include "render/heatmap_picture.hpp"
#include "tools/command.hpp"
#include "tools/heatmap_file.hpp"
#include "tools/output_guard.hpp"
#include "tools/picture_options.hpp"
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
  std::string heatmap;  // empty: no picture
  PictureOptions picture;
};

int run_compare(const CompareOptions& options) {
  engine::MetricsOptions metrics_options;
  if (options.peak_option->count() > 0) metrics_options.peak = options.peak;
  if (options.threshold_option->count() > 0) metrics_options.threshold = options.threshold;
  const bool heatmap = !options.heatmap.empty();
  if (heatmap) {
    // Refused before the (long) comparison, so a bad name costs nothing.
    check_picture_output(options.heatmap, options.picture.force);
    check_not_input(options.ref_path, options.heatmap);
    check_not_input(options.test_path, options.heatmap);
    metrics_options.keep_ref_distances = true;
  }
  const FileComparison comparison = compare_files(options.ref_path, options.test_path, metrics_options);
  if (heatmap) write_heatmap(comparison, options.picture.parsed_view(), options.picture.width, options.heatmap);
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
  sub->add_option("--heatmap", options->heatmap,
                  "Also write a PNG of the reference coloured by each point's D1 distance to TEST, "
                  "the worst 0.1 % marked");
  add_picture_options(*sub, options->picture, render::kMinHeatmapWidth,
                      "Heat map width in pixels, legend included");
  return [options] { return run_compare(*options); };
}

}  // namespace sspc::tools
