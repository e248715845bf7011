// sspc verify FILE [--reference ORIG]: every tile's checksum and streams,
// and with a reference the error of the decoded cloud. Exit 3 on failure.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "streaming/container_check.hpp"
#include "streaming/decompressor.hpp"
#include "streaming/scratch_dir.hpp"
#include "tools/cloud_comparison.hpp"
#include "tools/command.hpp"

namespace sspc::tools {

namespace {

constexpr int kVerifyFailed = 3;

struct VerifyArgs {
  std::string path;
  std::string reference;
  int threads = 0;
  bool json = false;
};

// Decodes the whole file to a scratch file and measures it.
FileComparison measure_against(const VerifyArgs& a) {
  const streaming::ScratchDir scratch(std::filesystem::temp_directory_path().string(), "sspc-verify-");
  streaming::DecompressOptions job;
  job.input = a.path;
  job.output = (std::filesystem::path(scratch.path()) / "decoded.ply").string();
  job.threads = a.threads;
  streaming::decompress_file(job);
  return compare_files(a.reference, job.output, {});
}

int run_verify(const VerifyArgs& a) {
  const streaming::ContainerCheck check = streaming::check_container(a.path, a.threads);
  if (!check.file_problem.empty()) {
    std::printf("%s: FAILED: %s\n", a.path.c_str(), check.file_problem.c_str());
    return kVerifyFailed;
  }
  for (const auto& bad : check.bad_tiles) std::printf("tile %zu: FAILED: %s\n", bad.tile, bad.reason.c_str());
  if (!check.passed()) {
    std::printf("%s: FAILED: %zu of %zu tiles\n", a.path.c_str(), check.bad_tiles.size(), check.tiles);
    return kVerifyFailed;
  }
  std::printf("%s: ok: %zu tiles, %llu seeds, every checksum and stream valid\n", a.path.c_str(),
              check.tiles, static_cast<unsigned long long>(check.seeds));
  if (a.reference.empty()) return 0;
  const FileComparison comparison = measure_against(a);
  const engine::CloudMetrics& m = comparison.geometry;
  if (a.json)
    std::printf("%s\n", comparison_json(comparison).c_str());
  else
    print_comparison(comparison);
  if (check.error_bound > 0) {
    // The guarantee is one-sided: every reference point near the output.
    const double worst = m.ref_to_test.hausdorff;
    const bool held = worst <= check.error_bound;
    std::fprintf(held && !a.json ? stdout : stderr, "%s: error bound %s: every reference point within %.6g, farthest %.6g\n",
                 a.path.c_str(), held ? "held" : "FAILED", check.error_bound, worst);
    if (!held) return kVerifyFailed;
  }
  return 0;
}

}  // namespace

CommandRunner add_verify_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "verify", "Check every tile of an .sspc file; with --reference, measure the decoded cloud");
  auto a = std::make_shared<VerifyArgs>();
  sub->add_option("FILE", a->path, "An .sspc file")->required();
  sub->add_option("--reference", a->reference, "The original cloud, to report the error metrics");
  sub->add_flag("--json", a->json, "Metrics as one JSON object");
  sub->add_option("-T,--threads", a->threads, "Worker threads (default 0: all cores)");
  return [a] { return run_verify(*a); };
}

}  // namespace sspc::tools
