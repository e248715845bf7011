// Clouds a scanner or a converter can really hand over, through the whole
// tiled pipeline (compress with small tiles, then decompress): uniform
// outliers added to a generated relief stay within bounds (and, a known
// failure, should leave no patches or artefacts at all); the
// degenerate clouds (every point twice, a sparse region beside a dense one,
// a line, a plane, one point repeated, a single point) give a valid output
// or a clear sspc::Error, with the bounds stated below.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "engine/metrics/cloud_metrics.hpp"
#include "error/error.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"
#include "tools/synth/relief_scan.hpp"
#include "tests/tools/synth_test_support.hpp"

namespace {

constexpr std::uint64_t kReliefPoints = 60000;
constexpr std::uint64_t kTilePoints = 8000;

struct Run {
  std::optional<std::vector<double>> decoded;  // empty when refused
  std::string error;
  sspc::ErrorCode code = sspc::ErrorCode::Internal;
  std::size_t tiles = 0;
  double direct_error = 0;  // how far a directly coded point may move
};

// Compresses `xyz` with tiles of `tile_points` and decodes it all; an
// sspc::Error from either step is the outcome, anything else fails the test.
Run round_trip(const std::vector<double>& xyz, std::uint64_t tile_points) {
  sspc::test::ScratchDir dir("bad-data");
  sspc::test::write_ply(dir.file("in.ply"), xyz);
  Run run;
  try {
    sspc::streaming::CompressOptions c;
    c.inputs = {dir.file("in.ply")};
    c.output = dir.file("out.sspc");
    c.tile_points = tile_points;
    c.threads = 2;
    const auto report = sspc::streaming::compress_file(c);
    run.tiles = report.tiles;
    run.direct_error = report.params.direct_error;
    sspc::streaming::DecompressOptions d;
    d.input = c.output;
    d.output = dir.file("out.ply");
    sspc::streaming::decompress_file(d);
    run.decoded = sspc::test::read_ply_points(d.output);
  } catch (const sspc::Error& e) {
    run.error = e.what();
    run.code = e.code();
  }
  return run;
}

std::vector<double> relief(std::uint64_t points, double* spacing = nullptr) {
  sspc::tools::ReliefScanGenerator generator(sspc::tools::ReliefScanOptions{points, 7, -1});
  if (spacing) *spacing = generator.spacing();
  return sspc::tools::test::drain(generator, 1 << 14);
}

std::array<double, 6> bounds(const std::vector<double>& xyz) {
  std::array<double, 6> b{1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    b[i % 3] = std::min(b[i % 3], xyz[i]);
    b[3 + i % 3] = std::max(b[3 + i % 3], xyz[i]);
  }
  return b;
}

// The share of `decoded` points farther than `distance` from `clean`.
double share_far(const std::vector<double>& clean, const std::vector<double>& decoded, double distance) {
  sspc::engine::MetricsOptions o;
  o.threshold = distance;
  return sspc::engine::compare_clouds(decoded, clean, o).share_d1_above_threshold;
}

// A refusal must say what is wrong, as an input problem, not a crash or a
// broken invariant.
void check_clear_refusal(const Run& run) {
  INFO("error: " << run.error);
  CHECK_FALSE(run.error.empty());
  CHECK(run.code != sspc::ErrorCode::Internal);
  CHECK(run.error.find("in.ply") != std::string::npos);
}

struct OutlierRuns {
  double spacing = 0;
  sspc::engine::CloudMetrics clean, dirty;  // both against the clean input
  double far = 0, far_clean = 0, far_dirty = 0;
};

// The relief alone and with 10 % outliers uniform in its bounding box (a
// slab 2.5 R thick) grown in z by `extra_depth` on either side, both
// compressed with small tiles and compared with the clean relief. "Far" is
// five spacings from the clean input.
OutlierRuns outlier_runs(double extra_depth) {
  OutlierRuns r;
  const std::vector<double> clean = relief(kReliefPoints, &r.spacing);
  std::vector<double> dirty = clean;
  auto box = bounds(clean);
  box[2] -= extra_depth;
  box[5] += extra_depth;
  sspc::test::CloudRng rng(11);
  for (std::uint64_t i = 0; i < kReliefPoints / 10; ++i)
    for (int a = 0; a < 3; ++a) dirty.push_back(rng.uniform(box[a], box[3 + a]));
  const Run clean_run = round_trip(clean, kTilePoints);
  const Run dirty_run = round_trip(dirty, kTilePoints);
  REQUIRE(clean_run.decoded);
  REQUIRE(dirty_run.decoded);
  REQUIRE(dirty_run.tiles >= 6);
  r.clean = sspc::engine::compare_clouds(clean, *clean_run.decoded);
  r.dirty = sspc::engine::compare_clouds(clean, *dirty_run.decoded);
  r.far = 5 * r.spacing;
  r.far_clean = share_far(clean, *clean_run.decoded, r.far);
  r.far_dirty = share_far(clean, *dirty_run.decoded, r.far);
  return r;
}

#define SSPC_INFO_OUTLIERS(r)                                                                            \
  INFO("D2 " << r.clean.d2_rmse << " -> " << r.dirty.d2_rmse << ", points " << r.clean.points_test      \
             << " -> " << r.dirty.points_test << ", far share " << r.far_clean << " -> " << r.far_dirty \
             << ", trimmed Hausdorff " << r.clean.hausdorff_trimmed << " -> " << r.dirty.hausdorff_trimmed)

// No patch and no artefact from the outliers: the decoded cloud is the
// clean run's, within small margins.
void require_no_outlier_artefacts(const OutlierRuns& r) {
  SSPC_INFO_OUTLIERS(r);
  CHECK(r.dirty.d2_rmse <= 1.25 * r.clean.d2_rmse);
  CHECK(r.far_dirty <= r.far_clean + 0.005);
  CHECK(std::abs(double(r.dirty.points_test) - double(r.clean.points_test)) <= 0.05 * r.clean.points_test);
  CHECK(r.dirty.hausdorff_trimmed <= 2 * r.clean.hausdorff_trimmed + r.far);
}

}  // namespace

// The outliers crowd the surface: about 14 of them lie within R of any
// point. Measured (spacing 0.00065): D2 0.000184 -> 0.000229, far share
// 0 -> 0.0002, points 59.0 K -> 59.5 K, trimmed Hausdorff 0.0013 -> 0.0025.
TEST_CASE("10 % uniform outliers in the relief's box make no patches or artefacts", "[tools][bad_data]") {
  require_no_outlier_artefacts(outlier_runs(0));
}

// The same outliers through a box ten times deeper: sparser, but far from
// any surface, where only the encoder's estimate of how many lie by chance
// near each other keeps weak evidence of structure from admitting them.
TEST_CASE("10 % uniform outliers in a deep box make no patches or artefacts", "[tools][bad_data]") {
  double spacing = 0;
  const auto box = bounds(relief(kReliefPoints, &spacing));
  require_no_outlier_artefacts(outlier_runs(5 * (box[5] - box[2])));
}

TEST_CASE("every point twice decodes like the cloud once", "[tools][bad_data]") {
  const std::vector<double> once = relief(kReliefPoints / 2);
  std::vector<double> twice = once;
  twice.insert(twice.end(), once.begin(), once.end());
  const Run once_run = round_trip(once, kTilePoints / 2);
  const Run twice_run = round_trip(twice, kTilePoints);
  REQUIRE(once_run.decoded);
  REQUIRE(twice_run.decoded);
  const auto m_once = sspc::engine::compare_clouds(once, *once_run.decoded);
  const auto m_twice = sspc::engine::compare_clouds(once, *twice_run.decoded);
  INFO("D2 " << m_once.d2_rmse << " -> " << m_twice.d2_rmse << ", points " << m_once.points_test << " -> "
             << m_twice.points_test);
  // The surface is the same; the decoder samples it at the density it
  // measured, which duplicates double.
  CHECK(m_twice.d2_rmse <= 1.25 * m_once.d2_rmse);
  CHECK(m_twice.points_test >= m_once.points_test);
  CHECK(m_twice.points_test <= 2.2 * m_once.points_test);
}

TEST_CASE("a sparse region beside a dense one keeps the dense one's accuracy", "[tools][bad_data]") {
  double spacing = 0;
  const std::vector<double> dense = relief(kReliefPoints, &spacing);
  const auto box = bounds(dense);
  const double middle = 0.5 * (box[0] + box[3]);
  std::vector<double> mixed, dense_half;
  for (std::size_t p = 0; p < dense.size(); p += 3) {
    const bool left = dense[p] < middle;
    // The right half keeps one point in 50: spacing about 7 times wider.
    if (!left && (p / 3) % 50 != 0) continue;
    mixed.insert(mixed.end(), dense.begin() + p, dense.begin() + p + 3);
    if (left) dense_half.insert(dense_half.end(), dense.begin() + p, dense.begin() + p + 3);
  }
  const Run run = round_trip(mixed, kTilePoints);
  REQUIRE(run.decoded);
  std::vector<double> decoded_left;
  for (std::size_t p = 0; p < run.decoded->size(); p += 3)
    if ((*run.decoded)[p] < middle - 2 * spacing)
      decoded_left.insert(decoded_left.end(), run.decoded->begin() + p, run.decoded->begin() + p + 3);
  const Run alone = round_trip(dense_half, kTilePoints);
  REQUIRE(alone.decoded);
  const auto m_mixed = sspc::engine::compare_clouds(dense_half, decoded_left);
  const auto m_alone = sspc::engine::compare_clouds(dense_half, *alone.decoded);
  INFO("dense half D2 " << m_alone.d2_rmse << " alone, " << m_mixed.d2_rmse << " beside the sparse half; "
                        << "far share " << share_far(dense_half, decoded_left, 5 * spacing));
  CHECK(m_mixed.d2_rmse <= 1.25 * m_alone.d2_rmse);
  // Nothing invented beside the dense half from the sparse one.
  CHECK(share_far(dense_half, decoded_left, 5 * spacing) <= 0.01);
}

TEST_CASE("a plane decodes within its spacing", "[tools][bad_data]") {
  std::vector<double> plane;
  sspc::test::CloudRng rng(5);
  for (int j = 0; j < 200; ++j)
    for (int i = 0; i < 200; ++i) plane.insert(plane.end(), {i + rng.uniform(-0.3, 0.3), j + rng.uniform(-0.3, 0.3), 0.0});
  const Run run = round_trip(plane, kTilePoints);
  REQUIRE(run.decoded);
  REQUIRE(run.tiles >= 4);
  // The patches' points lie within a tenth of the spacing of the plane; the
  // few at its rim that the patches' supports miss are coded directly, each
  // within the direct error.
  double worst = 0;
  std::size_t off = 0;
  for (std::size_t p = 2; p < run.decoded->size(); p += 3) {
    worst = std::max(worst, std::abs((*run.decoded)[p]));
    off += std::abs((*run.decoded)[p]) > 0.1;
  }
  const auto m = sspc::engine::compare_clouds(plane, *run.decoded);
  INFO("largest |z| " << worst << ", off by over 0.1: " << off << ", D1 " << m.d1_rmse << ", points "
                      << m.points_test << ", direct error " << run.direct_error);
  CHECK(off <= 0.02 * static_cast<double>(plane.size() / 3));
  CHECK(worst <= run.direct_error);
  CHECK(std::abs(double(m.points_test) - double(plane.size() / 3)) <= 0.1 * (plane.size() / 3));
}

TEST_CASE("clouds without a surface give an output or a clear error", "[tools][bad_data]") {
  std::vector<double> line, same, one{1.5, -2.5, 3.5};
  for (int i = 0; i < 20000; ++i) line.insert(line.end(), {0.01 * i, 0.02 * i, 5.0});
  for (int i = 0; i < 20000; ++i) same.insert(same.end(), {1.5, -2.5, 3.5});
  for (const auto& [name, xyz] : {std::pair{"a line", &line}, {"one point repeated", &same}, {"one point", &one}}) {
    CAPTURE(name);
    const Run run = round_trip(*xyz, 1000);
    if (!run.decoded) {
      check_clear_refusal(run);
      continue;
    }
    // Whatever comes out lies near the input: no point far from its box.
    const auto box = bounds(*xyz);
    double outside = 0;
    for (std::size_t p = 0; p < run.decoded->size(); ++p) {
      const std::size_t a = p % 3;
      outside = std::max({outside, box[a] - (*run.decoded)[p], (*run.decoded)[p] - box[3 + a]});
    }
    INFO(run.decoded->size() / 3 << " points out, up to " << outside << " outside the input's box");
    // A line has no plane: its patches decode to a ribbon along it, 0.26
    // wide at most when measured (R 0.69, spacing 0.022).
    CHECK(outside <= 0.4);
  }
}
