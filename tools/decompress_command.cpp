// sspc decompress IN.sspc [-o OUT | -c] [--format F] [--bbox x0,y0,z0,x1,y1,z1 | --tiles i,j,...]
//                 [--spacing S | --points-per-unit-area D] [-T N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "error/error.hpp"
#include "io/container_reader.hpp"
#include "io/output_target.hpp"
#include "streaming/decompressor.hpp"
#ifdef SSPC_WITH_MPI
#include <filesystem>

#include "streaming/mpi_compression.hpp"
#include "streaming/rank_parts.hpp"
#include "streaming/scratch_dir.hpp"
#endif
#include "tools/command.hpp"
#include "tools/input_spool.hpp"
#include "tools/output_guard.hpp"
#include "tools/output_names.hpp"
#include "tools/progress_meter.hpp"
#include "tools/query_box.hpp"
#include "tools/run_summary.hpp"

namespace sspc::tools {

namespace {

// The decoder resamples the surface at the density it measured, so counts
// differ a little; past this share the cloud is worth a look.
constexpr double kCountWarningShare = 0.10;

struct DecompressArgs {
  streaming::DecompressOptions job;
  std::string output, format;  // as typed; empty: derived from the input
  std::vector<double> bbox;
  std::vector<long long> tiles;  // as typed: negative ones are refused
  std::string attributes;
  double spacing = 0, points_per_unit_area = 0;  // as typed, when their options are given
  CLI::Option *spacing_opt = nullptr, *density_opt = nullptr;
  bool force = false, quiet = false, progress = false, to_stdout = false;
  bool split = false;  // under mpirun: one file per rank
};

// The input points the decoded ones stand for: the file's, or the chosen
// tiles', less the tiles skipped as corrupt. None for a box: the file does
// not say how many of its points fall inside one.
std::optional<std::uint64_t> points_in(const std::string& input, const DecompressArgs& a,
                                       const streaming::DecompressionReport& r) {
  if (!a.bbox.empty()) return std::nullopt;
  try {
    const io::ContainerReader reader = io::ContainerReader::open_file(input);
    std::uint64_t n = 0;
    if (!a.job.tiles) {
      n = reader.header().input_point_count;
    } else {
      for (const std::size_t t : *a.job.tiles) n += reader.tile(t).point_count;
    }
    for (const streaming::SkippedTile& s : r.skipped) n -= std::min(n, reader.tile(s.tile).point_count);
    return n;
  } catch (const Error&) {
    return std::nullopt;  // decoded already: only the summary misses the count
  }
}

void print_summary(const std::string& output, const streaming::DecompressionReport& r,
                   std::optional<std::uint64_t> in) {
  const std::string of = in ? "; " + std::to_string(*in) + " points in" : "";
  std::fprintf(stderr, "sspc: %llu points from %llu seeds in %llu of %llu tiles (read %llu tile bytes) to %s, %.2f s%s\n",
               static_cast<unsigned long long>(r.points_out), static_cast<unsigned long long>(r.seeds),
               static_cast<unsigned long long>(r.tiles), static_cast<unsigned long long>(r.tiles_in_file),
               static_cast<unsigned long long>(r.bytes_read), io::output_label(output).c_str(), r.seconds, of.c_str());
}

void warn_about_counts(const DecompressArgs& a, const std::string& output, const streaming::DecompressionReport& r,
                       std::optional<std::uint64_t> in) {
  if (!a.bbox.empty() && r.points_out == 0)
    std::fprintf(stderr, "sspc: warning: --bbox %s holds no decoded point: %s has none\n", box_text(a.bbox).c_str(),
                 io::output_label(output).c_str());
  // A requested spacing is meant to move the count away from the input's.
  if (!in || *in == 0 || a.job.density.given()) return;
  const double out = static_cast<double>(r.points_out), want = static_cast<double>(*in);
  if (std::abs(out - want) > kCountWarningShare * want)
    std::fprintf(stderr,
                 "sspc: warning: %llu points decoded for %llu input points (%+.0f %%): the decoder resamples the "
                 "surface at the density it measured, and this is far from it (sspc compare shows how far)\n",
                 static_cast<unsigned long long>(r.points_out), static_cast<unsigned long long>(*in),
                 100.0 * (out - want) / want);
}

// Tile numbers as typed: CLI11 would wrap "-1" around to 2^64 - 1.
std::vector<std::size_t> tile_numbers(const std::vector<long long>& typed) {
  std::vector<std::size_t> tiles;
  for (const long long t : typed) {
    if (t < 0) throw Error(ErrorCode::InvalidArgument, "--tiles " + std::to_string(t) + ": tile numbers start at 0");
    tiles.push_back(static_cast<std::size_t>(t));
  }
  return tiles;
}

// --spacing or --points-per-unit-area, checked: InvalidArgument (exit 2)
// for a value that is not positive and finite.
streaming::DensityRequest requested_density(const DecompressArgs& a) {
  const auto given = [](const CLI::Option* o, double v) { return *o ? std::optional<double>(v) : std::nullopt; };
  return streaming::checked_density(given(a.spacing_opt, a.spacing), given(a.density_opt, a.points_per_unit_area));
}

int run_decompress(DecompressArgs& a) {
  const std::string input = a.job.input;
  a.job.density = requested_density(a);
  const std::string output = point_output_name(a.output, a.to_stdout, a.format, input);
  check_output(output, a.force, binary_points(output));
  a.job.output = output;
  if (!a.bbox.empty()) a.job.box = query_box(a.bbox);
  if (!a.tiles.empty()) a.job.tiles = tile_numbers(a.tiles);
  // A salvaged file is reported here, with the rest of the summary.
  a.job.fail_after_salvage = false;
  if (!a.attributes.empty()) a.job.attributes = io::parse_attribute_selection(a.attributes);
  InputSpool spool(scratch_directory("", output));
  a.job.input = spool.readable(input);
  return with_user_names(spool, [&] {
    check_not_input(a.job.input, output);
    streaming::DecompressionReport r;
    {
      ProgressMeter meter(ProgressMeter::mode_for(a.progress, a.quiet));
      a.job.progress = meter.sink();
      r = streaming::decompress_file(a.job);
    }
    const std::string label = io::output_label(output);
    for (const std::string& n : r.notes) std::fprintf(stderr, "sspc: warning: %s: %s\n", label.c_str(), n.c_str());
    for (const auto& s : r.skipped)
      std::fprintf(stderr, "sspc: warning: skipped corrupt tile %zu: %s\n", s.tile, spool.user_names(s.reason).c_str());
    const std::optional<std::uint64_t> in = points_in(a.job.input, a, r);
    warn_about_counts(a, output, r, in);
    if (!a.quiet) print_summary(output, r, in);
    if (r.salvage) {
      // Whatever came back, the file is damaged: the status says so.
      std::fprintf(stderr, "sspc: error: %s\n",
                   spool.user_names(streaming::salvage_summary(input, *r.salvage)).c_str());
      return 1;
    }
    return 0;
  });
}

#ifdef SSPC_WITH_MPI
// "scene.laz" for rank 3: "scene.3.laz".
std::string rank_output_name(const std::string& output, int rank) {
  const std::filesystem::path p(output);
  return (p.parent_path() / (p.stem().string() + "." + std::to_string(rank) + p.extension().string())).string();
}

// The tiles to decode (all, or --tiles) and rank `rank`'s contiguous run of
// them, by their point counts (streaming::contiguous_share). For one ordered
// file, rank 0 writes the file, so it takes the first tile when the share
// would leave it none.
std::vector<std::size_t> rank_share(const DecompressArgs& a, int rank, int ranks, bool rank_0_writes) {
  const io::ContainerReader reader = io::ContainerReader::open_file(a.job.input);
  std::vector<std::size_t> tiles = a.tiles.empty() ? std::vector<std::size_t>{} : tile_numbers(a.tiles);
  if (a.tiles.empty())
    for (std::size_t t = 0; t < reader.tile_count(); ++t) tiles.push_back(t);
  std::vector<std::uint64_t> points;
  for (std::size_t t : tiles) points.push_back(t < reader.tile_count() ? reader.tile(t).point_count : 0);
  const auto run = [&](int r) { return streaming::contiguous_share(points, r, ranks); };
  auto [first, last] = run(rank);
  if (rank_0_writes && !tiles.empty() && run(0).first == run(0).second) {
    if (rank == 0) std::tie(first, last) = std::pair<std::size_t, std::size_t>{0, 1};
    else if (first == 0) first = std::min<std::size_t>(1, last);
  }
  return {tiles.begin() + static_cast<std::ptrdiff_t>(first), tiles.begin() + static_cast<std::ptrdiff_t>(last)};
}

void print_mpi_summary(const streaming::DecompressionReport& r, const std::string& what, int ranks) {
  const std::uint64_t points = streaming::sum_over_ranks(r.points_out);
  const std::uint64_t tiles = streaming::sum_over_ranks(r.tiles);
  if (what.empty()) return;
  if (points == 0) std::fprintf(stderr, "sspc: warning: no decoded point in the tiles and box asked for\n");
  std::fprintf(stderr, "sspc: %llu points from %llu tiles, %s, %d ranks\n", static_cast<unsigned long long>(points),
               static_cast<unsigned long long>(tiles), what.c_str(), ranks);
}

// Under mpirun: each rank decodes a contiguous run of the tiles. With
// --split, into a file of its own: the files in rank order hold a whole
// decode's points in its order. Otherwise into one file, the one a single
// process writes (streaming/rank_parts.hpp): the ranks after the first
// write parts in a scratch directory beside the output, which must be one
// every rank sees, and rank 0 writes its run and then theirs.
int run_decompress_mpi(DecompressArgs& a) {
  const streaming::MpiSession session;
  const int rank = session.rank();
  const bool lead = rank == 0;
  try {
    std::vector<std::size_t> share;
    std::string output;
    session.agree([&] {
      if (a.job.input == "-" || a.to_stdout)
        throw Error(ErrorCode::InvalidArgument, "under mpirun, decompress reads and writes files, not - or stdout");
      output = point_output_name(a.output, false, a.format, a.job.input);
      if (a.split) output = rank_output_name(output, rank);
      check_output(output, a.force, binary_points(output));
      check_not_input(a.job.input, output);
      if (!a.bbox.empty()) a.job.box = query_box(a.bbox);
      if (!a.attributes.empty()) a.job.attributes = io::parse_attribute_selection(a.attributes);
      a.job.density = requested_density(a);
      share = rank_share(a, rank, session.size(), !a.split);
    });
    std::optional<streaming::ScratchDir> parts;
    session.agree([&] {
      if (!a.split && lead) parts.emplace(scratch_directory("", output), ".sspc-ranks-");
    });
    const std::string parts_dir = a.split ? std::string() : streaming::text_from_rank(lead ? parts->path() : "", 0);
    streaming::OrderedOutput ordered;
    streaming::DecompressionReport r;
    session.agree([&] {
      // Rank 0 writes the ordered file even when no tile is asked for.
      if (share.empty() && (a.split || !lead)) return;
      a.job.tiles = share;
      a.job.output = output;
      if (!a.split && lead) {
        a.job.open_writer = [&](const io::PointWriterOptions& o) { return ordered.open(output, o); };
      } else if (!a.split) {
        if (!std::filesystem::is_directory(parts_dir))
          throw Error(ErrorCode::Io, parts_dir + ": the directory rank 0 made beside the output is not visible here: "
                                                 "the output's directory must be one every rank shares (or give --split)");
        a.job.output = streaming::rank_part_path(parts_dir, rank);
        a.job.open_writer = [&](const io::PointWriterOptions& o) {
          return io::open_point_writer(a.job.output, streaming::rank_part_options(o));
        };
      }
      ProgressMeter meter(ProgressMeter::mode_for(a.progress && lead, a.quiet || !lead));
      if (lead) a.job.progress = meter.sink();
      r = streaming::decompress_file(a.job);
    });
    session.agree([&] {
      if (a.split || !lead) return;
      std::vector<std::string> files;
      for (int k = 1; k < session.size(); ++k) files.push_back(streaming::rank_part_path(parts_dir, k));
      ProgressMeter meter(ProgressMeter::mode_for(a.progress, a.quiet));
      ordered.finish(files, meter.sink());
      const std::string label = io::output_label(output);
      for (const std::string& n : r.notes) std::fprintf(stderr, "sspc: warning: %s: %s\n", label.c_str(), n.c_str());
    });
    const std::string what = a.quiet || !lead ? std::string()
                             : a.split        ? "one file per rank that had tiles (" + io::output_label(output) + ", ...)"
                                              : "written in order to " + io::output_label(output);
    print_mpi_summary(r, what, session.size());
    return 0;
  } catch (const Error& e) {
    return end_job_with_error(session, e);
  }
}
#endif

}  // namespace

CommandRunner add_decompress_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("decompress", "Decompress an .sspc file, all of it or a region, into a point cloud");
  auto a = std::make_shared<DecompressArgs>();
  sub->add_option("IN", a->job.input, "Input .sspc file, - for stdin")->required();
  auto* output = sub->add_option("-o,--output", a->output,
                                 "Output cloud, - for stdout; the extension picks the format (.ply .las .laz .pcd "
                                 ".xyz) (default: IN without .sspc, as .ply; stdout when IN is -)");
  sub->add_flag("-c,--stdout", a->to_stdout, "Write to stdout")->excludes(output);
  sub->add_option("--format", a->format,
                  "Format of stdout, or of the output name derived from IN (default ply); a named output's "
                  "extension must agree")
      ->check(CLI::IsMember({"ply", "las", "laz", "pcd", "xyz", "csv"}));
  auto* bbox = sub->add_option("--bbox", a->bbox,
                               "Only the points in this box, x0,y0,z0,x1,y1,z1 (reads only the tiles it meets); -inf or inf "
                               "leaves a side open")
                   ->delimiter(',')
                   ->expected(6);
  sub->add_option("--tiles", a->tiles, "Only these tiles, i,j,... (numbers as `sspc info` lists them)")
      ->delimiter(',')
      ->excludes(bbox);
  sub->add_flag("--skip-corrupt", a->job.skip_corrupt,
                "Decode every tile that passes its checks and warn about the others");
  sub->add_option("--attributes", a->attributes,
                  "Attributes to give back: all the file has (default), none, or names such as intensity,rgb");
  a->spacing_opt = sub->add_option("--spacing", a->spacing,
                                  "Median spacing of the output, in file units and in the measure of the input's own "
                                  "(`sspc info` shows it): every region keeps (input spacing / S)^2 of its points, "
                                  "so 2x the input's spacing gives a quarter of them (coarser reads the same tiles "
                                  "and does less work; finer works too)");
  a->density_opt = sub->add_option("--points-per-unit-area", a->points_per_unit_area,
                                   "One density everywhere: the surface sampled on a square lattice of step "
                                   "1/sqrt(D), the direct points thinned to one per cube of that side")
                       ->excludes(a->spacing_opt);
  sub->add_option("-T,--threads", a->job.threads, "Worker threads (default 0: all cores)")->check(CLI::Range(0, 4096));
  sub->add_flag("--progress", a->progress, "Report progress on stderr even when it is not a terminal");
  sub->add_flag("-f,--force", a->force, "Overwrite an existing output");
  sub->add_flag("-q,--quiet", a->quiet, "No progress and no summary on stderr");
#ifdef SSPC_WITH_MPI
  sub->add_flag("--split", a->split,
                "Under mpirun: each rank writes its own file, OUT.<rank>.ext (without it: one file, in order)");
  if (streaming::started_by_mpi_launcher()) return [a] { return run_decompress_mpi(*a); };
#endif
  return [a] { return run_decompress(*a); };
}

}  // namespace sspc::tools
