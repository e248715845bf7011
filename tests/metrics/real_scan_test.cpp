// The metrics on a real scan: bun000 is the first 40,256 points of the
// merged bunny, so one direction is exactly zero. Skipped without the data.
#include <filesystem>
#include <memory>
#include <string>

#include <catch2/catch.hpp>

#include "engine/metrics/cloud_metrics.hpp"
#include "io/ply_reader.hpp"
#include "io/point_reader.hpp"

namespace {

sspc::io::PointBlock read_scan(const std::string& path) {
  const std::unique_ptr<sspc::io::PointReader> reader = sspc::io::open_ply_reader(path);
  return sspc::io::read_all(*reader);
}

}  // namespace

TEST_CASE("a single bunny scan against the merged scans", "[metrics][data]") {
  const std::filesystem::path dir(SSPC_SHARED_DATA);
  const std::filesystem::path single = dir / "bunny-bun000-scan.ply";
  const std::filesystem::path merged = dir / "bunny-scans-merged.ply";
  if (!std::filesystem::exists(single) || !std::filesystem::exists(merged)) {
    WARN("skipped: real scans not found in " << dir.string());
    return;
  }
  const sspc::io::PointBlock part = read_scan(single.string());
  const sspc::io::PointBlock whole = read_scan(merged.string());
  REQUIRE(part.size() == 40256);
  REQUIRE(whole.size() == 362272);

  const sspc::engine::CloudMetrics m = sspc::engine::compare_clouds(part.xyz, whole.xyz);
  REQUIRE(m.ref_to_test.d1_rmse == 0.0);
  REQUIRE(m.ref_to_test.hausdorff == 0.0);
  REQUIRE(m.share_d1_above_threshold == 0.0);
  REQUIRE(m.test_to_ref.d1_rmse > 0.0);
  REQUIRE(m.d1_rmse == m.test_to_ref.d1_rmse);
  REQUIRE(m.hausdorff == m.test_to_ref.hausdorff);
  REQUIRE(m.hausdorff_trimmed <= m.hausdorff);
  // The data README gives 0.000516 m as the median spacing of this scan
  // (from a 10,000-point sample).
  REQUIRE(m.threshold == Approx(0.000516).epsilon(0.02));
  // Largest side of the scan's box, from the README's bounding box.
  REQUIRE(m.peak == Approx(0.0610 + 0.0948).epsilon(0.002));
}
