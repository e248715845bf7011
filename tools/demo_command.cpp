// sspc demo: generate a sample relief scan, compress, decompress, compare.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <unistd.h>

#include "engine/metrics/cloud_metrics.hpp"
#include "io/ply_writer.hpp"
#include "streaming/cloud_loader.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"
#include "tools/command.hpp"
#include "tools/run_summary.hpp"
#include "tools/synth/point_count.hpp"
#include "tools/synth/range_scan.hpp"
#include "tools/synth/relief_scan.hpp"

namespace sspc::tools {

namespace {

struct DemoArgs {
  std::string points = "300000";  // as synth takes them: 300K, 1M, ...
  int threads = 0;
  std::string keep;  // directory to keep the files in; empty: a removed temp dir
};

void write_sample(const std::string& path, std::uint64_t points) {
  ReliefScanGenerator generator(ReliefScanOptions{points, 1, -1});
  io::PlyWriter writer(path, generator.points());
  io::PointBlock block;
  while (generator.next(block, 1 << 16) > 0) writer.write(block);
  writer.commit();
}

// Removes the scratch directory however the demo ends.
struct ScratchDir {
  std::filesystem::path path;
  bool keep;
  ~ScratchDir() {
    std::error_code ec;
    if (!keep) std::filesystem::remove_all(path, ec);
  }
};

int run_demo(const DemoArgs& a) {
  namespace fs = std::filesystem;
  const std::uint64_t points = parse_point_count(a.points, kMaxScanPoints);
  ScratchDir dir{a.keep.empty() ? fs::temp_directory_path() / ("sspc-demo-" + std::to_string(::getpid()))
                                : fs::path(a.keep),
                 !a.keep.empty()};
  fs::create_directories(dir.path);
  const std::string sample = (dir.path / "sample.ply").string();
  const std::string packed = (dir.path / "sample.sspc").string();
  const std::string decoded = (dir.path / "decoded.ply").string();
  std::fprintf(stderr, "sspc demo: generating a %llu-point relief scan\n",
               static_cast<unsigned long long>(points));
  write_sample(sample, points);

  streaming::CompressOptions c;
  c.inputs = {sample};
  c.output = packed;
  c.threads = a.threads;
  const streaming::CompressionReport cr = streaming::compress_file(c);
  streaming::DecompressOptions d;
  d.input = packed;
  d.output = decoded;
  d.threads = a.threads;
  const streaming::DecompressionReport dr = streaming::decompress_file(d);

  const streaming::LoadedCloud ref = streaming::load_cloud(sample);
  const streaming::LoadedCloud out = streaming::load_cloud(decoded);
  const engine::CloudMetrics m = engine::compare_clouds(ref.points.xyz, out.points.xyz);
  const double bpp = bits_per_point(cr.bytes, cr.points_in);
  std::printf("input       %llu points (%s)\n", static_cast<unsigned long long>(cr.points_in), sample.c_str());
  std::printf("compressed  %llu bytes, %.4f bpp, %llu seeds, R %.4g, %.2f s (%.2f M points/s)\n",
              static_cast<unsigned long long>(cr.bytes), bpp, static_cast<unsigned long long>(cr.seeds),
              cr.params.radius, cr.seconds, static_cast<double>(cr.points_in) / cr.seconds * 1e-6);
  std::printf("decompressed %llu points, %.2f s (%.2f M points/s)\n",
              static_cast<unsigned long long>(dr.points_out), dr.seconds,
              static_cast<double>(dr.points_out) / dr.seconds * 1e-6);
  std::printf("D1 RMSE %.4g (PSNR %.2f dB), D2 RMSE %.4g (PSNR %.2f dB), noise %.3g\n", m.d1_rmse,
              m.d1_psnr, m.d2_rmse, m.d2_psnr, cr.params.target_error);
  std::printf("Hausdorff %.4g, without the worst 0.1 %%: %.4g\n", m.hausdorff, m.hausdorff_trimmed);
  if (!a.keep.empty()) std::printf("files kept in %s\n", dir.path.c_str());
  return 0;
}

}  // namespace

CommandRunner add_demo_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("demo", "Generate a sample scan, compress, decompress and compare");
  auto a = std::make_shared<DemoArgs>();
  sub->add_option("--points", a->points, "Points of the sample scan, e.g. 300K or 2M (default 300000)");
  sub->add_option("-T,--threads", a->threads, "Worker threads (default 0: all cores)")->check(CLI::Range(0, 4096));
  sub->add_option("--keep", a->keep, "Keep the generated files in this directory");
  return [a] { return run_demo(*a); };
}

}  // namespace sspc::tools
