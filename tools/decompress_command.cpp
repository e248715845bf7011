// sspc decompress IN.sspc -o OUT [--bbox x0,y0,z0,x1,y1,z1 | --tiles i,j,...] [-T N]
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "error/error.hpp"
#include "streaming/decompressor.hpp"
#include "tools/command.hpp"
#include "tools/output_guard.hpp"
#include "tools/progress_meter.hpp"
#include "tools/query_box.hpp"

namespace sspc::tools {

namespace {

struct DecompressArgs {
  streaming::DecompressOptions job;
  std::vector<double> bbox;
  std::vector<std::size_t> tiles;
  std::string attributes;
  bool force = false, quiet = false, progress = false;
};

int run_decompress(DecompressArgs& a) {
  check_output_path(a.job.input, a.job.output, a.force);
  if (!a.bbox.empty()) a.job.box = query_box(a.bbox);
  if (!a.tiles.empty()) a.job.tiles = a.tiles;
  if (!a.attributes.empty()) a.job.attributes = io::parse_attribute_selection(a.attributes);
  streaming::DecompressionReport r;
  {
    ProgressMeter meter(ProgressMeter::mode_for(a.progress, a.quiet));
    a.job.progress = meter.sink();
    r = streaming::decompress_file(a.job);
  }
  for (const std::string& n : r.notes)
    std::fprintf(stderr, "sspc: warning: %s: %s\n", a.job.output.c_str(), n.c_str());
  for (const auto& s : r.skipped)
    std::fprintf(stderr, "sspc: warning: skipped corrupt tile %zu: %s\n", s.tile, s.reason.c_str());
  if (!a.quiet)
    std::fprintf(stderr, "sspc: %llu points from %llu seeds in %llu of %llu tiles (read %llu tile bytes), %.2f s\n",
                 static_cast<unsigned long long>(r.points_out), static_cast<unsigned long long>(r.seeds),
                 static_cast<unsigned long long>(r.tiles), static_cast<unsigned long long>(r.tiles_in_file),
                 static_cast<unsigned long long>(r.bytes_read), r.seconds);
  return 0;
}

}  // namespace

CommandRunner add_decompress_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("decompress", "Decompress an .sspc file, all of it or a region, into a point cloud");
  auto a = std::make_shared<DecompressArgs>();
  sub->add_option("IN", a->job.input, "Input .sspc file")->required();
  sub->add_option("-o,--output", a->job.output, "Output cloud; the extension picks the format (.ply .las .pcd .xyz)")->required();
  auto* bbox = sub->add_option("--bbox", a->bbox,
                               "Only the points in this box, x0,y0,z0,x1,y1,z1 (reads only the tiles it meets)")
                   ->delimiter(',')
                   ->expected(6);
  sub->add_option("--tiles", a->tiles, "Only these tiles, i,j,... (numbers as `sspc info` lists them)")
      ->delimiter(',')
      ->excludes(bbox);
  sub->add_flag("--skip-corrupt", a->job.skip_corrupt,
                "Decode every tile that passes its checks and warn about the others");
  sub->add_option("--attributes", a->attributes,
                  "Attributes to give back: all the file has (default), none, or names such as intensity,rgb");
  sub->add_option("-T,--threads", a->job.threads, "Worker threads (default 0: all cores)");
  sub->add_flag("--progress", a->progress, "Report progress on stderr even when it is not a terminal");
  sub->add_flag("-f,--force", a->force, "Overwrite an existing output");
  sub->add_flag("-q,--quiet", a->quiet, "No progress and no summary on stderr");
  return [a] { return run_decompress(*a); };
}

}  // namespace sspc::tools
