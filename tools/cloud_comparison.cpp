#include "tools/cloud_comparison.hpp"

#include <cmath>
#include <cstdio>
#include <span>
#include <utility>

#include "streaming/cloud_loader.hpp"
#include "tools/json_writer.hpp"

namespace sspc::tools {

namespace {

// Loads a cloud without its non-finite points, saying how many were dropped.
streaming::LoadedCloud load_finite(const std::string& path) {
  streaming::LoadedCloud cloud = streaming::load_cloud(path);
  if (cloud.dropped_non_finite > 0)
    std::fprintf(stderr, "sspc: warning: %s: dropped %llu point(s) with non-finite coordinates\n",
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

}  // namespace

std::string comparison_json(const FileComparison& c) {
  const engine::CloudMetrics& m = c.geometry;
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
      .add_number("share_d2_above_threshold", m.share_d2_above_threshold)
      .add_objects("attributes", attributes_json(c.attributes));
  if (c.attributes.colour) json.add_object("colour", colour_json(*c.attributes.colour));
  return json.str();
}

namespace {

void print_row(const char* label, double forward, double backward, double symmetric) {
  std::printf("%-18s %15.6g %15.6g %15.6g\n", label, forward, backward, symmetric);
}

}  // namespace

void print_comparison(const FileComparison& c) {
  const engine::CloudMetrics& m = c.geometry;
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
  print_attribute_table(c.attributes);
}

FileComparison compare_files(const std::string& ref_path, const std::string& test_path,
                             const engine::MetricsOptions& options) {
  streaming::LoadedCloud ref = load_finite(ref_path);
  const streaming::LoadedCloud test = load_finite(test_path);
  const bool use_normals = normals_usable(ref.points);
  if (ref.points.has_normals() && !use_normals)
    std::fprintf(stderr,
                 "sspc: warning: %s: some normals are zero or not finite; "
                 "estimating reference normals instead\n",
                 ref_path.c_str());
  FileComparison c;
  c.geometry = engine::compare_clouds(ref.points.xyz, test.points.xyz, options,
                                      use_normals ? std::span<const float>(ref.points.normals)
                                                  : std::span<const float>());
  c.attributes = compare_attributes(ref.points, test.points);
  if (options.keep_ref_distances) c.ref_xyz = std::move(ref.points.xyz);
  return c;
}

}  // namespace sspc::tools
