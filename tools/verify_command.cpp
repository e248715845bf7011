// sspc verify FILE [--reference ORIG] [--json]: every tile's checksum and
// streams, and with a reference whether the decoded cloud matches it within
// the bound the file states. Exit 3 on failure; --json prints exactly one
// JSON document whatever the outcome.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "streaming/container_check.hpp"
#include "streaming/decompressor.hpp"
#include "streaming/scratch_dir.hpp"
#include "tools/cloud_comparison.hpp"
#include "tools/command.hpp"
#include "tools/json_writer.hpp"

namespace sspc::tools {

namespace {

constexpr int kVerifyFailed = 3;
// Without --max-error a file promises no bound on every point, but its
// parameters state the distance past which an input point is coded
// directly or left out as an outlier: a decoded cloud that matches its
// input has few reference points beyond it. On the shared scans at the
// default and at 4 and 8 times the noise, at most 0.6 % are (outliers and
// the noise of sparse edges); an unrelated cloud has nearly all.
constexpr double kMostBeyondDirect = 0.02;

struct VerifyArgs {
  std::string path;
  std::string reference;
  int threads = 0;
  bool json = false;
};

// What the file promises of its decoded points against its input.
struct StatedBound {
  double distance = 0;
  bool every_point = false;  // --max-error: every input point within it
};

StatedBound stated_bound(const streaming::ContainerCheck& check) {
  if (check.error_bound > 0) return {check.error_bound, true};
  return {check.direct_distance, false};
}

// Decodes the whole file to a scratch file and measures it, counting the
// reference points farther than `threshold`.
FileComparison measure_against(const VerifyArgs& a, double threshold) {
  const streaming::ScratchDir scratch(std::filesystem::temp_directory_path().string(), "sspc-verify-");
  streaming::DecompressOptions job;
  job.input = a.path;
  job.output = (std::filesystem::path(scratch.path()) / "decoded.ply").string();
  job.threads = a.threads;
  streaming::decompress_file(job);
  engine::MetricsOptions options;
  options.threshold = threshold;
  return compare_files(a.reference, job.output, options);
}

struct BoundVerdict {
  bool held = true;
  std::string text;
};

BoundVerdict judge(const StatedBound& bound, const engine::CloudMetrics& m) {
  char line[256];
  if (bound.every_point) {
    // The guarantee is one-sided: every reference point near the output.
    const double worst = m.ref_to_test.hausdorff;
    const bool held = worst <= bound.distance;
    std::snprintf(line, sizeof line, "error bound %s: every reference point within %.6g, farthest %.6g",
                  held ? "held" : "FAILED", bound.distance, worst);
    return {held, line};
  }
  const double beyond = m.share_d1_above_threshold;
  const bool held = beyond <= kMostBeyondDirect;
  std::snprintf(line, sizeof line, "match %s: %.3g %% of the reference points beyond the file's direct distance %.6g "
                "(at most %.3g %% expected)", held ? "held" : "FAILED", 100 * beyond, bound.distance,
                100 * kMostBeyondDirect);
  return {held, line};
}

JsonObjectWriter check_json(const VerifyArgs& a, const streaming::ContainerCheck& check) {
  std::vector<JsonObjectWriter> bad;
  for (const auto& t : check.bad_tiles) {
    JsonObjectWriter j;
    j.add_unsigned("tile", t.tile).add_string("reason", t.reason);
    bad.push_back(std::move(j));
  }
  JsonObjectWriter out;
  out.add_string("file", a.path)
      .add_bool("streams_valid", check.passed())
      .add_unsigned("tiles", check.tiles)
      .add_unsigned("seeds", check.seeds)
      .add_objects("bad_tiles", bad);
  if (!check.file_problem.empty()) out.add_string("file_problem", check.file_problem);
  return out;
}

int run_verify(const VerifyArgs& a) {
  const streaming::ContainerCheck check = streaming::check_container(a.path, a.threads);
  JsonObjectWriter json = check_json(a, check);
  if (!check.passed()) {
    if (a.json) {
      json.add_bool("passed", false);
      std::printf("%s\n", json.str().c_str());
      return kVerifyFailed;
    }
    if (!check.file_problem.empty()) std::printf("%s: FAILED: %s\n", a.path.c_str(), check.file_problem.c_str());
    for (const auto& bad : check.bad_tiles) std::printf("tile %zu: FAILED: %s\n", bad.tile, bad.reason.c_str());
    if (check.file_problem.empty())
      std::printf("%s: FAILED: %zu of %zu tiles\n", a.path.c_str(), check.bad_tiles.size(), check.tiles);
    return kVerifyFailed;
  }
  if (!a.json)
    std::printf("%s: ok: %zu tiles, %llu seeds, every checksum and stream valid\n", a.path.c_str(), check.tiles,
                static_cast<unsigned long long>(check.seeds));
  bool passed = true;
  if (!a.reference.empty()) {
    const StatedBound bound = stated_bound(check);
    const FileComparison comparison = measure_against(a, bound.distance);
    const BoundVerdict verdict = judge(bound, comparison.geometry);
    passed = verdict.held;
    if (a.json) {
      JsonObjectWriter b;
      b.add_number("distance", bound.distance)
          .add_string("kind", bound.every_point ? "every point within (--max-error)" : "direct distance")
          .add_bool("held", verdict.held)
          .add_string("verdict", verdict.text);
      json.add_raw("reference", comparison_json(comparison)).add_object("bound", b);
    } else {
      print_comparison(comparison);
      // A failed check is a diagnostic: stderr, as every failure's message.
      std::fprintf(verdict.held ? stdout : stderr, "%s: %s\n", a.path.c_str(), verdict.text.c_str());
    }
  }
  if (a.json) {
    json.add_bool("passed", passed);
    std::printf("%s\n", json.str().c_str());
  }
  return passed ? 0 : kVerifyFailed;
}

}  // namespace

CommandRunner add_verify_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "verify", "Check every tile of an .sspc file; with --reference, check the decoded cloud against the original");
  auto a = std::make_shared<VerifyArgs>();
  sub->add_option("FILE", a->path, "An .sspc file")->required();
  sub->add_option("--reference", a->reference,
                  "The original cloud: report the error metrics and fail (exit 3) unless the decoded cloud matches "
                  "it within the bound the file states");
  sub->add_flag("--json", a->json, "One JSON document: the checks, the metrics and the verdict");
  sub->add_option("-T,--threads", a->threads, "Worker threads (default 0: all cores)")->check(CLI::Range(0, 4096));
  return [a] { return run_verify(*a); };
}

}  // namespace sspc::tools
