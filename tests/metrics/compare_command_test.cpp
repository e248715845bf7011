// `sspc compare` run in-process on PLY files written here: JSON and table
// output, non-finite points dropped, options forwarded, errors passed on.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <catch2/catch.hpp>

#include "engine/metrics/cloud_metrics.hpp"
#include "error/error.hpp"
#include "tests/metrics/test_clouds.hpp"
#include "tools/command.hpp"
#include "tools/json_writer.hpp"
#include "tests/error_test_support.hpp"

namespace {

namespace fs = std::filesystem;

// One per process, removed at its exit: ctest runs the test cases as
// parallel processes, which must not write each other's captured output or
// input files.
fs::path scratch_dir() {
  static const struct Scratch {
    fs::path dir = fs::path(SSPC_BINARY_DIR) / ("metrics_compare_test-" + std::to_string(::getpid()));
    Scratch() { fs::create_directories(dir); }
    ~Scratch() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } scratch;
  return scratch.dir;
}

// Ascii PLY with double coordinates, printed to round-trip exactly.
std::string write_ply(const std::string& name, const std::vector<double>& xyz,
                      const std::vector<float>& normals = {}) {
  const std::string path = (scratch_dir() / name).string();
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\nelement vertex " << xyz.size() / 3
      << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (!normals.empty()) out << "property float nx\nproperty float ny\nproperty float nz\n";
  out << "end_header\n";
  char buffer[64];
  for (std::size_t i = 0; i < xyz.size() / 3; ++i) {
    for (std::size_t c = 0; c < 3; ++c) {
      std::snprintf(buffer, sizeof buffer, "%.17g ", xyz[3 * i + c]);
      out << buffer;
    }
    for (std::size_t c = 0; c < (normals.empty() ? 0 : 3); ++c) {
      std::snprintf(buffer, sizeof buffer, "%.9g ", double(normals[3 * i + c]));
      out << buffer;
    }
    out << "\n";
  }
  REQUIRE(out.good());
  return path;
}

// Redirects one standard stream to a file for its lifetime.
class CapturedStream {
 public:
  CapturedStream(FILE* stream, const std::string& file) : stream_(stream), path_(file) {
    std::fflush(stream_);
    saved_ = dup(fileno(stream_));
    REQUIRE(std::freopen(path_.c_str(), "w", stream_) != nullptr);
  }
  ~CapturedStream() { restore(); }
  std::string text() {
    restore();
    std::ifstream in(path_);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }

 private:
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stream_);
    dup2(saved_, fileno(stream_));
    close(saved_);
    saved_ = -1;
    clearerr(stream_);
  }
  FILE* stream_;
  std::string path_;
  int saved_ = -1;
};

struct RunResult {
  int status = -1;
  std::string out;
  std::string err;
};

RunResult run_compare(const std::string& arguments) {
  CLI::App app{"sspc"};
  const sspc::tools::CommandRunner runner = sspc::tools::add_compare_command(app);
  app.parse("compare " + arguments, false);
  RunResult result;
  CapturedStream out(stdout, (scratch_dir() / "stdout.txt").string());
  CapturedStream err(stderr, (scratch_dir() / "stderr.txt").string());
  try {
    result.status = runner();
  } catch (...) {
    out.text();
    err.text();
    throw;
  }
  result.out = out.text();
  result.err = err.text();
  return result;
}

std::string expected_json(const sspc::engine::CloudMetrics& m) {
  sspc::tools::JsonObjectWriter w;
  w.add_unsigned("points_ref", m.points_ref)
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
      .add_objects("attributes", std::span<const sspc::tools::JsonObjectWriter>());
  return w.str() + "\n";
}

using sspc::test::require_error;

}  // namespace

TEST_CASE("compare --json prints exactly the metrics of the finite points", "[metrics][compare]") {
  sspc::test::SplitMix64 rng(17);
  const std::vector<double> ref = sspc::test::wavy_surface(400, 3.0, 0.5, 0.01, rng);
  const std::vector<double> test = sspc::test::jittered(ref, 0.02, rng);
  std::vector<double> test_with_bad = test;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  test_with_bad.insert(test_with_bad.begin() + 30, {nan, 1.0, 2.0});
  test_with_bad.insert(test_with_bad.end(), {1.0, std::numeric_limits<double>::infinity(), 0.0});
  const std::string ref_path = write_ply("ref.ply", ref);
  const std::string test_path = write_ply("test_bad.ply", test_with_bad);

  const RunResult r = run_compare(ref_path + " " + test_path + " --json");
  REQUIRE(r.status == 0);
  REQUIRE(r.out == expected_json(sspc::engine::compare_clouds(ref, test)));
  REQUIRE(r.out.find("\"points_test\":400,") != std::string::npos);
  REQUIRE(r.err.find(test_path) != std::string::npos);
  REQUIRE(r.err.find("dropped 2 point(s)") != std::string::npos);
}

TEST_CASE("compare --json writes null for an infinite PSNR and forwards the options",
          "[metrics][compare]") {
  const std::vector<double> grid = sspc::test::plane_grid(12, 12, 0.25);
  const std::string path = write_ply("grid.ply", grid);
  const RunResult r = run_compare(path + " " + path + " --json --peak 10 --threshold 0.5");
  REQUIRE(r.status == 0);
  REQUIRE(r.err.empty());
  REQUIRE(r.out ==
          "{\"points_ref\":144,\"points_test\":144,\"peak\":10,\"threshold\":0.5,\"d1_rmse\":0,"
          "\"d2_rmse\":0,\"d1_psnr\":null,\"d2_psnr\":null,\"d1_rmse_ref_to_test\":0,"
          "\"d1_rmse_test_to_ref\":0,\"d2_rmse_ref_to_test\":0,\"d2_rmse_test_to_ref\":0,"
          "\"hausdorff\":0,\"hausdorff_trimmed\":0,\"share_d1_above_threshold\":0,"
          "\"share_d2_above_threshold\":0,\"attributes\":[]}\n");
}

TEST_CASE("compare uses the reference normals of the file", "[metrics][compare]") {
  const std::vector<double> ref = sspc::test::plane_grid(10, 10, 0.25);
  const std::vector<double> test = sspc::test::translated(ref, 0, 0, 0.5);
  // 60 degrees from the shift: D2 = 0.5 * cos 60 = 0.25.
  std::vector<float> normals;
  for (std::size_t i = 0; i < 100; ++i) normals.insert(normals.end(), {0.0f, 0.866025404f, 0.5f});
  const std::string ref_path = write_ply("ref_normals.ply", ref, normals);
  const std::string test_path = write_ply("test_lifted.ply", test);
  const RunResult r = run_compare(ref_path + " " + test_path + " --json");
  REQUIRE(r.out == expected_json(sspc::engine::compare_clouds(ref, test, {}, normals)));
  REQUIRE(r.out.find("\"d2_rmse\":0.25") != std::string::npos);
}

TEST_CASE("compare prints an aligned table by default", "[metrics][compare]") {
  const std::vector<double> ref = sspc::test::plane_grid(10, 10, 0.25);
  const std::string ref_path = write_ply("table_ref.ply", ref);
  const std::string test_path = write_ply("table_test.ply", sspc::test::translated(ref, 0, 0, 0.125));
  const RunResult r = run_compare(ref_path + " " + test_path);
  REQUIRE(r.status == 0);
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t end; (end = r.out.find('\n', start)) != std::string::npos; start = end + 1)
    lines.push_back(r.out.substr(start, end - start));
  REQUIRE(lines.size() == 12);
  REQUIRE(lines[0].find("ref->test") != std::string::npos);
  REQUIRE(lines[1].rfind("D1 RMSE", 0) == 0);
  REQUIRE(lines[1].find("0.125") != std::string::npos);
  // Columns line up: every three-value row has the same length as the header.
  for (std::size_t i = 1; i <= 6; ++i) REQUIRE(lines[i].size() == lines[0].size());
  REQUIRE(lines[9].find("100") != std::string::npos);
}

TEST_CASE("compare passes on the errors of reading and measuring", "[metrics][compare][errors]") {
  const std::vector<double> grid = sspc::test::plane_grid(4, 4, 0.25);
  const std::string good = write_ply("small.ply", grid);
  const std::string empty = write_ply("empty.ply", {});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string all_nan = write_ply("all_nan.ply", {nan, 0, 0, 0, nan, 0});
  const std::string missing = (scratch_dir() / "does_not_exist.ply").string();

  require_error([&] { run_compare(missing + " " + good); }, sspc::ErrorCode::Io, missing);
  require_error([&] { run_compare(good + " " + empty); }, sspc::ErrorCode::InvalidArgument,
                "test cloud is empty");
  require_error([&] { run_compare(all_nan + " " + good); }, sspc::ErrorCode::InvalidArgument,
                "reference cloud is empty");
  require_error([&] { run_compare(good + " " + good + " --peak -1"); },
                sspc::ErrorCode::InvalidArgument, "peak");
}
