// sspc compress IN -o OUT.sspc [--error E] [--radius R] ... [-T N]
#include <cstdio>
#include <memory>

#include "streaming/compressor.hpp"
#include "tools/command.hpp"
#include "tools/output_guard.hpp"

namespace sspc::tools {

namespace {

struct CompressArgs {
  streaming::CompressOptions job;
  double error = 0, radius = 0;
  int atoms = 0, sparsity = 0, min_neighbors = 0;
  bool force = false, quiet = false;
  CLI::Option *error_opt, *radius_opt, *atoms_opt, *sparsity_opt, *min_opt;
};

int run_compress(CompressArgs& a) {
  check_output_path(a.job.input, a.job.output, a.force);
  if (*a.error_opt) a.job.codec.error = a.error;
  if (*a.radius_opt) a.job.codec.radius = a.radius;
  if (*a.atoms_opt) a.job.codec.atoms = a.atoms;
  if (*a.sparsity_opt) a.job.codec.sparsity = a.sparsity;
  if (*a.min_opt) a.job.codec.min_neighbors = a.min_neighbors;
  const streaming::CompressionReport r = streaming::compress_file(a.job);
  if (!a.quiet) {
    if (r.dropped_non_finite > 0)
      std::fprintf(stderr, "sspc: warning: %s: dropped %llu points with non-finite coordinates\n",
                   a.job.input.c_str(), static_cast<unsigned long long>(r.dropped_non_finite));
    const double bpp = r.points_in ? 8.0 * static_cast<double>(r.bytes) / static_cast<double>(r.points_in) : 0;
    std::fprintf(stderr,
                 "sspc: %llu points, %llu seeds, %llu outliers, %llu bytes, %.4f bpp, %.2f s "
                 "(R %.6g, error %.6g)\n",
                 static_cast<unsigned long long>(r.points_in), static_cast<unsigned long long>(r.seeds),
                 static_cast<unsigned long long>(r.uncovered), static_cast<unsigned long long>(r.bytes),
                 bpp, r.seconds, r.params.radius, r.params.target_error);
  }
  return 0;
}

}  // namespace

CommandRunner add_compress_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("compress", "Compress a point cloud (PLY) into an .sspc file");
  auto a = std::make_shared<CompressArgs>();
  sub->add_option("IN", a->job.input, "Input cloud (PLY)")->required();
  sub->add_option("-o,--output", a->job.output, "Output .sspc file")->required();
  a->error_opt = sub->add_option("--error", a->error,
      "Target accuracy in file units, e.g. the scanner precision (default: measured noise)");
  a->radius_opt = sub->add_option("--radius", a->radius,
      "Patch radius R in file units (default: about bins^2 points per patch)");
  sub->add_option("--bins", a->job.codec.bins, "Radial bins per patch side (default 16)");
  a->atoms_opt = sub->add_option("--atoms", a->atoms, "Dictionary atoms (default 32)");
  a->sparsity_opt = sub->add_option("--sparsity", a->sparsity, "Most atoms per patch (default 8)");
  a->min_opt = sub->add_option("--min-neighbors", a->min_neighbors,
      "Fewest points within R for a seed (default bins^2/16)");
  sub->add_flag("--grow-dictionary", a->job.grow_dictionary,
      "Add atoms until the dictionary meets the error target (up to --atoms)");
  sub->add_option("-T,--threads", a->job.threads, "Worker threads (default 0: all cores)");
  sub->add_flag("-f,--force", a->force, "Overwrite an existing output");
  sub->add_flag("-q,--quiet", a->quiet, "No summary on stderr");
  return [a] { return run_compress(*a); };
}

}  // namespace sspc::tools
