// `sspc compare REF TEST`: distortion of TEST against the reference REF, as
// a table or as one JSON object.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "engine/metrics/cloud_metrics.hpp"
#include "streaming/cloud_loader.hpp"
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

// Loads a cloud without its non-finite points, saying how many were dropped.
streaming::LoadedCloud load_finite(const std::string& path) {
  streaming::LoadedCloud cloud = streaming::load_cloud(path);
  if (cloud.dropped_non_finite > 0)
    std::fprintf(stderr, "sspc compare: warning: %s: dropped %llu point(s) with non-finite coordinates\n",
                 path.c_str(), static_cast<unsigned long long>(cloud.dropped_non_finite));
  return cloud;
}

// File normals are only trusted when every one of them can be normalised;
// otherwise the reference normals are estimated as if the file had none.
bool normals_usable(const io::PointBlock& block) {
  if (!block.has_normals()) return false;
  for (std::size_t i = 0; i < block.size(); ++i) {
    const float* n = &block.normals[3 * i];
    const double length_sq = double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2];
    if (!std::isfinite(length_sq) || length_sq == 0) return false;
  }
  return true;
}

std::string metrics_json(const engine::CloudMetrics& m) {
  JsonObjectWriter json;
  json.add_unsigned("points_ref", m.points_ref)
      .add_unsigned("points_test", m.points_test)
      .add_number("peak", m.peak)
      .add_number("threshold", m.threshold)
      .add_number("d1_rmse", m.d1_rmse)
      .add_number("d2_rmse", m.d2_rmse)
      .add_number("d1_psnr", m.d1_psnr)
      .add_number("d2_psnr", m.d2_psnr)
      .add_number("d1_rmse_ref_to_test", m.ref_to_test.d1_rmse)
      .add_number("d1_rmse_test_to_ref", m.test_to_ref.d1_rmse)
      .add_number("d2_rmse_ref_to_test", m.ref_to_test.d2_rmse)
      .add_number("d2_rmse_test_to_ref", m.test_to_ref.d2_rmse)
      .add_number("hausdorff", m.hausdorff)
      .add_number("hausdorff_trimmed", m.hausdorff_trimmed)
      .add_number("share_d1_above_threshold", m.share_d1_above_threshold)
      .add_number("share_d2_above_threshold", m.share_d2_above_threshold);
  return json.str();
}

void print_row(const char* label, double forward, double backward, double symmetric) {
  std::printf("%-18s %15.6g %15.6g %15.6g\n", label, forward, backward, symmetric);
}

void print_table(const engine::CloudMetrics& m) {
  const engine::DirectionMetrics& f = m.ref_to_test;
  const engine::DirectionMetrics& b = m.test_to_ref;
  std::printf("%-18s %15s %15s %15s\n", "", "ref->test", "test->ref", "symmetric");
  print_row("D1 RMSE", f.d1_rmse, b.d1_rmse, m.d1_rmse);
  print_row("D2 RMSE", f.d2_rmse, b.d2_rmse, m.d2_rmse);
  print_row("D1 PSNR (dB)", engine::psnr_db(f.d1_mse, m.peak), engine::psnr_db(b.d1_mse, m.peak),
            m.d1_psnr);
  print_row("D2 PSNR (dB)", engine::psnr_db(f.d2_mse, m.peak), engine::psnr_db(b.d2_mse, m.peak),
            m.d2_psnr);
  print_row("Hausdorff", f.hausdorff, b.hausdorff, m.hausdorff);
  print_row("Hausdorff 99.9%", f.hausdorff_trimmed, b.hausdorff_trimmed, m.hausdorff_trimmed);
  std::printf("%-18s %15.6g\n", "share D1 > thr", m.share_d1_above_threshold);
  std::printf("%-18s %15.6g\n", "share D2 > thr", m.share_d2_above_threshold);
  std::printf("%-18s %15zu %15zu\n", "points", m.points_ref, m.points_test);
  std::printf("%-18s %15.6g\n", "peak", m.peak);
  std::printf("%-18s %15.6g\n", "threshold", m.threshold);
}

int run_compare(const CompareOptions& options) {
  const streaming::LoadedCloud ref = load_finite(options.ref_path);
  const streaming::LoadedCloud test = load_finite(options.test_path);
  engine::MetricsOptions metrics_options;
  if (options.peak_option->count() > 0) metrics_options.peak = options.peak;
  if (options.threshold_option->count() > 0) metrics_options.threshold = options.threshold;
  const bool use_normals = normals_usable(ref.points);
  if (ref.points.has_normals() && !use_normals)
    std::fprintf(stderr,
                 "sspc compare: warning: %s: some normals are zero or not finite; "
                 "estimating reference normals instead\n",
                 options.ref_path.c_str());
  const engine::CloudMetrics metrics = engine::compare_clouds(
      ref.points.xyz, test.points.xyz, metrics_options,
      use_normals ? std::span<const float>(ref.points.normals) : std::span<const float>());
  if (options.json)
    std::printf("%s\n", metrics_json(metrics).c_str());
  else
    print_table(metrics);
  return 0;
}

}  // namespace

CommandRunner add_compare_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "compare", "Distortion of TEST against the reference REF (MPEG D1/D2, PSNR, Hausdorff)");
  auto options = std::make_shared<CompareOptions>();
  sub->add_option("REF", options->ref_path, "Reference cloud (PLY)")->required();
  sub->add_option("TEST", options->test_path, "Cloud to measure (PLY)")->required();
  sub->add_flag("--json", options->json, "Print one JSON object instead of the table");
  options->peak_option = sub->add_option(
      "--peak", options->peak, "PSNR peak (default: largest side of the reference bounding box)");
  options->threshold_option = sub->add_option(
      "--threshold", options->threshold,
      "Distance for the shares of badly reproduced points (default: median reference spacing)");
  return [options] { return run_compare(*options); };
}

}  // namespace sspc::tools
