// sspc decompress IN.sspc -o OUT.ply [-T N]
#include <cstdio>
#include <memory>

#include "streaming/decompressor.hpp"
#include "tools/command.hpp"
#include "tools/output_guard.hpp"

namespace sspc::tools {

namespace {

struct DecompressArgs {
  streaming::DecompressOptions job;
  bool force = false, quiet = false;
};

int run_decompress(DecompressArgs& a) {
  check_output_path(a.job.input, a.job.output, a.force);
  const streaming::DecompressionReport r = streaming::decompress_file(a.job);
  if (!a.quiet)
    std::fprintf(stderr, "sspc: %llu points from %llu seeds in %llu tiles, %.2f s\n",
                 static_cast<unsigned long long>(r.points_out), static_cast<unsigned long long>(r.seeds),
                 static_cast<unsigned long long>(r.tiles), r.seconds);
  return 0;
}

}  // namespace

CommandRunner add_decompress_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("decompress", "Decompress an .sspc file into a PLY cloud");
  auto a = std::make_shared<DecompressArgs>();
  sub->add_option("IN", a->job.input, "Input .sspc file")->required();
  sub->add_option("-o,--output", a->job.output, "Output cloud (PLY)")->required();
  sub->add_option("-T,--threads", a->job.threads, "Worker threads (default 0: all cores)");
  sub->add_flag("-f,--force", a->force, "Overwrite an existing output");
  sub->add_flag("-q,--quiet", a->quiet, "No summary on stderr");
  return [a] { return run_decompress(*a); };
}

}  // namespace sspc::tools
