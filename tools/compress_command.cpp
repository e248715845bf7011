// sspc compress IN... [-o OUT.sspc | -c] [--error E] [--radius R] ... [-T N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "error/error.hpp"
#include "io/multi_file_reader.hpp"
#include "io/output_target.hpp"
#include "io/point_format.hpp"
#include "io/region_filter.hpp"

#include "streaming/compressor.hpp"
#ifdef SSPC_WITH_MPI
#include "streaming/mpi_compression.hpp"
#endif
#include "tools/command.hpp"
#include "tools/byte_size.hpp"
#include "tools/input_spool.hpp"
#include "tools/output_guard.hpp"
#include "tools/output_names.hpp"
#include "tools/progress_meter.hpp"
#include "tools/query_box.hpp"
#include "tools/rate_floor.hpp"
#include "tools/run_summary.hpp"
#include "tools/synth/point_count.hpp"

namespace sspc::tools {

namespace {

// "intensity=4,rgb=2" to steps by name. Throws InvalidArgument.
std::map<std::string, double> parse_attribute_steps(const std::string& text) {
  std::map<std::string, double> steps;
  std::size_t from = 0;
  while (from < text.size()) {
    const std::size_t comma = std::min(text.find(',', from), text.size());
    const std::string item = text.substr(from, comma - from);
    const std::size_t eq = item.find('=');
    char* end = nullptr;
    const double step = eq == std::string::npos ? 0 : std::strtod(item.c_str() + eq + 1, &end);
    if (eq == std::string::npos || eq == 0 || end == item.c_str() + eq + 1 || *end != '\0')
      throw Error(ErrorCode::InvalidArgument, "--attribute-step \"" + item + "\": expected NAME=STEP, e.g. intensity=4");
    steps[item.substr(0, eq)] = step;
    from = comma + 1;
  }
  return steps;
}

constexpr std::uint64_t kMaxTilePoints = std::uint64_t{1} << 26;
// Points read per look into a --bbox for whether it holds any.
constexpr std::size_t kBoxProbePoints = std::size_t{1} << 16;

struct CompressArgs {
  streaming::CompressOptions job;
  double error = 0, radius = 0, max_error = 0;
  int atoms = 0, sparsity = 0, min_neighbors = 0, dictionary_bits = 0;
  std::vector<std::string> inputs;  // files, directories, @lists, "-"
  std::string output;               // -o as typed; empty: derived from the input
  std::string memory, tile_points, attributes, attribute_steps, columns;
  std::vector<double> bbox;
  bool force = false, quiet = false, progress = false, to_stdout = false;
  CLI::Option *error_opt, *radius_opt, *atoms_opt, *sparsity_opt, *min_opt, *max_error_opt, *dictionary_bits_opt;
};

// Whether any input point lies in the crop box. Reads until the first one
// (a COPC file only the nodes that meet the box): an empty crop is refused
// before any output exists, where the compressor would write an empty
// file (or fail to measure a spacing) only after reading everything.
bool crop_holds_a_point(const std::vector<std::string>& inputs, const io::RegionBox& box,
                        const std::vector<std::size_t>& xyz_columns) {
  io::PointBlock block;
  io::PointReaderOptions options;
  options.xyz_columns = xyz_columns;
  for (const std::string& in : inputs)
    if (io::open_cropped_reader(in, box, options)->read(block, kBoxProbePoints) > 0) return true;
  return false;
}

void apply_options(CompressArgs& a) {
  // main() tuned the allocator to keep freed memory (sspc/process.hpp).
  a.job.keep_freed_blocks = false;
  if (*a.error_opt) a.job.codec.error = a.error;
  if (*a.radius_opt) a.job.codec.radius = a.radius;
  if (*a.max_error_opt) a.job.codec.max_error = a.max_error;
  if (*a.atoms_opt) a.job.codec.atoms = a.atoms;
  if (*a.sparsity_opt) a.job.codec.sparsity = a.sparsity;
  if (*a.dictionary_bits_opt) a.job.codec.dictionary_bits = a.dictionary_bits;
  if (*a.min_opt) a.job.codec.min_neighbors = a.min_neighbors;
  if (!a.memory.empty()) a.job.memory_budget = parse_byte_size(a.memory);
  if (!a.tile_points.empty()) a.job.tile_points = parse_point_count(a.tile_points, kMaxTilePoints);
  if (!a.attributes.empty()) a.job.attributes = io::parse_attribute_selection(a.attributes);
  if (!a.attribute_steps.empty()) a.job.attribute_steps = parse_attribute_steps(a.attribute_steps);
  if (!a.bbox.empty()) a.job.crop = query_box(a.bbox).region();
  if (!a.columns.empty()) a.job.xyz_columns = io::parse_column_list(a.columns);
}

// What was read and written: the first line of every summary.
void print_sizes(const std::string& label, const std::string& output, const streaming::CompressionReport& r,
                 std::uint64_t in_bytes) {
  std::fprintf(stderr, "sspc: %s: %llu points, %llu bytes -> %s: %llu bytes, ratio %s, %.4f bpp, %.2f s\n",
               label.c_str(), static_cast<unsigned long long>(r.points_in),
               static_cast<unsigned long long>(in_bytes), io::output_label(output).c_str(),
               static_cast<unsigned long long>(r.bytes), ratio_text(in_bytes, r.bytes).c_str(),
               bits_per_point(r.bytes, r.points_in), r.seconds);
}

// What the encoder measured of its own output: a sample of the input points
// against the decoded surface and cells (engine::SampledError).
void print_achieved(const engine::SampledError& e) {
  if (e.samples == 0) return;
  const double rms = std::sqrt(e.squared_sum / static_cast<double>(e.samples));
  char far[96] = "";
  if (e.far > 0)
    std::snprintf(far, sizeof far, "; %zu farther than %.6g (outliers left out)", e.far, e.far_distance);
  std::fprintf(stderr, "sspc: achieved D1 error, input to output, on 1 point in %zu: RMS %.6g, largest %.6g%s\n",
               engine::SampledError::kErrorSampleStride, rms, e.max, far);
}

// How the points were coded. Outliers are named only when some were
// dropped: under --max-error every point is kept.
void print_coding(const streaming::CompressionReport& r) {
  const bool bounded = r.params.error_bound;
  if (r.params.kept_points) {
    std::fprintf(stderr, "sspc: %llu points kept, each within %.6g of itself, in %s\n",
                 static_cast<unsigned long long>(r.points_in), r.params.direct_error,
                 count_of(r.tiles, "tile").c_str());
    return;
  }
  std::string coded = count_of(r.tiles, "tile") + ", " + count_of(r.seeds, "seed") + ", " +
                      std::to_string(r.direct_points) + " points coded directly";
  if (r.swept_points > 0) coded += " (" + std::to_string(r.swept_points) + " as sensor sweeps)";
  if (!bounded && r.uncovered > 0) coded += ", " + count_of(r.uncovered, "outlier") + " dropped";
  char accuracy[96];
  if (bounded)
    std::snprintf(accuracy, sizeof accuracy, "target error %.6g, every input point within %.6g",
                  r.params.target_error, r.params.direct_error);
  else
    std::snprintf(accuracy, sizeof accuracy, "target error %.6g", r.params.target_error);
  std::fprintf(stderr, "sspc: %s; R %.6g, %s\n", coded.c_str(), r.params.radius, accuracy);
  print_achieved(r.achieved);
}

// Where a larger --error stops lowering the rate, from how R followed the
// error (engine::RadiusGrowth), as `info` says it of the file.
void print_rate_floor(const streaming::CompressionReport& r) {
  CodedBytes coded;
  for (int s = 0; s < engine::kTileStreamCount; ++s) coded.streams[s] = r.stream_bytes[s];
  coded.file = r.bytes;
  coded.direct_points = r.direct_points;
  const std::string floor = rate_floor_text(r.params, coded, error_reach(r.params, coded));
  if (!floor.empty()) std::fprintf(stderr, "sspc: rate floor: %s\n", floor.c_str());
}

void print_summary(const std::string& label, const std::string& output, const streaming::CompressionReport& r,
                   std::uint64_t in_bytes) {
  for (const std::string& n : r.notes) std::fprintf(stderr, "sspc: note: %s\n", n.c_str());
  print_sizes(label, output, r, in_bytes);
  if (r.resumed_tiles > 0)
    std::fprintf(stderr, "sspc: resumed: %llu of %s taken from the journal\n",
                 static_cast<unsigned long long>(r.resumed_tiles), count_of(r.tiles, "tile").c_str());
  print_coding(r);
  print_rate_floor(r);
  if (r.attributes.empty()) return;
  std::string names;
  for (const io::StoredAttribute& s : r.attributes) names += (names.empty() ? "" : ", ") + s.field.name;
  std::fprintf(stderr, "sspc: %zu attributes kept (%s): %llu bytes, %.4f bpp\n", r.attributes.size(), names.c_str(),
               static_cast<unsigned long long>(r.attribute_bytes), bits_per_point(r.attribute_bytes, r.points_in));
}

void print_warnings(const std::string& label, const streaming::CompressionReport& r) {
  for (const std::string& d : r.dropped_fields)
    std::fprintf(stderr, "sspc: warning: %s: not kept: %s\n", label.c_str(), d.c_str());
  if (r.dropped_non_finite > 0)
    std::fprintf(stderr, "sspc: warning: %s: dropped %llu points with non-finite coordinates\n", label.c_str(),
                 static_cast<unsigned long long>(r.dropped_non_finite));
}

int run_compress(CompressArgs& a) {
  const std::string output = container_output_name(a.output, a.to_stdout, a.inputs);
  check_output(output, a.force, true);
  warn_unless_container_name(output);
  a.job.output = output;
  apply_options(a);
  if (a.job.resume && io::resolve_output(output).kind == io::OutputKind::stream)
    throw Error(ErrorCode::InvalidArgument, "--resume: " + io::output_label(output) +
                                                " is a stream: the journal goes beside an output file");
  // Buckets and copies of piped inputs: never in /dev beside a device.
  if (a.job.temp_dir.empty() && io::resolve_output(output).kind == io::OutputKind::stream)
    a.job.temp_dir = scratch_directory("", output);
  InputSpool spool(scratch_directory(a.job.temp_dir, output));
  std::vector<std::string> readable;
  for (const std::string& in : a.inputs) readable.push_back(spool.readable(in));
  return with_user_names(spool, [&] {
    a.job.inputs = io::expand_point_inputs(readable);
    for (const std::string& in : a.job.inputs) check_not_input(in, output);
    const std::string label = spool.user_names(io::scene_label(a.job.inputs));
    if (a.job.crop && !crop_holds_a_point(a.job.inputs, *a.job.crop, a.job.xyz_columns)) {
      // Exit 1, not 2: the box is well formed; this input has nothing in it.
      std::fprintf(stderr, "sspc: error: %s: no point inside --bbox %s: nothing to compress, %s not written\n",
                   label.c_str(), box_text(a.bbox).c_str(), io::output_label(output).c_str());
      return 1;
    }
    streaming::CompressionReport r;
    {
      ProgressMeter meter(ProgressMeter::mode_for(a.progress, a.quiet));
      a.job.progress = meter.sink();
      r = streaming::compress_file(a.job);
    }
    if (a.quiet) return 0;
    print_warnings(label, r);
    print_summary(label, output, r, file_bytes(a.job.inputs));
    return 0;
  });
}

#ifdef SSPC_WITH_MPI
// Each rank's tiles and rate while it coded: where the load balance by
// tile size fell short, and which rank the job waited for.
void print_coding_by_rank(const streaming::CompressionReport::SplitCoding& c) {
  std::string tiles, rates;
  for (std::size_t r = 0; r < c.tiles.size(); ++r) {
    char text[48];
    std::snprintf(text, sizeof text, "%s%llu", r ? " " : "", static_cast<unsigned long long>(c.tiles[r]));
    tiles += text;
    const double rate = c.seconds[r] > 0 ? static_cast<double>(c.points[r]) / c.seconds[r] / 1e6 : 0;
    std::snprintf(text, sizeof text, "%s%.2f (%.1f s)", r ? " " : "", rate, c.seconds[r]);
    rates += text;
  }
  std::fprintf(stderr, "sspc: coding: tiles by rank: %s; M points/s by rank: %s\n", tiles.c_str(), rates.c_str());
}

// Under mpirun: one job over the ranks (streaming/mpi_compression.hpp).
// Every rank parses and checks the same arguments; rank 0 alone reports,
// and an error reaches every rank's exit status but only rank 0's stderr.
int run_compress_mpi(CompressArgs& a) {
  const streaming::MpiSession session;
  const bool lead = session.rank() == 0;
  try {
    std::string output;
    session.agree([&] {
      for (const std::string& in : a.inputs)
        if (in == "-") throw Error(ErrorCode::InvalidArgument, "under mpirun the inputs are files every rank reads, not -");
      output = container_output_name(a.output, a.to_stdout, a.inputs);
      if (io::resolve_output(output).kind == io::OutputKind::stream)
        throw Error(ErrorCode::InvalidArgument, "under mpirun the output is a file the ranks write together, not " +
                                                    io::output_label(output));
      check_output(output, a.force, true);
      if (lead) warn_unless_container_name(output);
      a.job.output = output;
      apply_options(a);
      a.job.inputs = io::expand_point_inputs(a.inputs);
      for (const std::string& in : a.job.inputs) check_not_input(in, output);
      if (lead && a.job.crop && !crop_holds_a_point(a.job.inputs, *a.job.crop, a.job.xyz_columns))
        throw Error(ErrorCode::Io, io::scene_label(a.job.inputs) + ": no point inside --bbox " + box_text(a.bbox) +
                                       ": nothing to compress, " + io::output_label(output) + " not written");
    });
    streaming::CompressionReport r;
    {
      ProgressMeter meter(ProgressMeter::mode_for(a.progress && lead, a.quiet || !lead));
      if (lead) a.job.progress = meter.sink();
      r = streaming::compress_file_mpi(a.job, session);
    }
    if (a.quiet || !lead) return 0;
    const std::string label = io::scene_label(a.job.inputs);
    print_warnings(label, r);
    print_summary(label, output, r, file_bytes(a.job.inputs));
    std::fprintf(stderr, "sspc: %d ranks\n", session.size());
    // Pass 1's reads: each rank its share of the input (docs/scaling.md).
    std::string read, cpu;
    for (std::uint64_t n : r.pass1.points_read) read += (read.empty() ? "" : " ") + std::to_string(n);
    for (double t : r.pass1.cpu_seconds) {
      char text[32];
      std::snprintf(text, sizeof text, "%s%.3f", cpu.empty() ? "" : " ", t);
      cpu += text;
    }
    std::fprintf(stderr, "sspc: pass 1: points read by rank: %s of %llu\n", read.c_str(),
                 static_cast<unsigned long long>(r.points_in + r.dropped_non_finite));
    std::fprintf(stderr, "sspc: pass 1: %.2f s on rank 0, CPU seconds by rank: %s\n", r.pass1.wall_seconds,
                 cpu.c_str());
    print_coding_by_rank(r.coding);
    return 0;
  } catch (const Error& e) {
    return end_job_with_error(session, e);
  }
}
#endif

}  // namespace

CommandRunner add_compress_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("compress", "Compress a point cloud into an .sspc file, out of core, tile by tile");
  auto a = std::make_shared<CompressArgs>();
  sub->add_option("IN", a->inputs,
                  "Input cloud (PLY, LAS, LAZ, PCD or XYZ, detected from the content), - for stdin; several files, a "
                  "directory of them or @list.txt are one scene, whatever their order")
      ->required();
  auto* output = sub->add_option("-o,--output", a->output,
                                 "Output .sspc file, - for stdout (default: IN with its extension replaced by "
                                 ".sspc; stdout when IN is -)");
  sub->add_flag("-c,--stdout", a->to_stdout, "Write to stdout")->excludes(output);
  a->error_opt = sub->add_option("--error", a->error,
      "Target accuracy in file units, e.g. the scanner precision (default: measured noise)");
  a->radius_opt = sub->add_option("--radius", a->radius,
      "Patch radius R in file units, in every tile (default: about bins^2 points per patch, "
      "each tile at its own density)");
  a->max_error_opt = sub->add_option("--max-error", a->max_error,
      "Guarantee: every input point within this distance of the output (points the patches miss "
      "are coded directly)");
  sub->add_option("--bins", a->job.codec.bins, "Radial bins per patch side (default 16)");
  a->atoms_opt = sub->add_option("--atoms", a->atoms, "Dictionary atoms (default: up to 12, or to 32 by the cloud's patch count; 4 to 12 where the bytes fewer "
      "save outweigh the error they add)");
  a->sparsity_opt = sub->add_option("--sparsity", a->sparsity, "Most atoms per patch (default 8, or --atoms when fewer)");
  a->dictionary_bits_opt = sub->add_option("--dictionary-bits", a->dictionary_bits,
      "Precision of the stored atoms' samples, 2..16 (default: 3 to 7, where the bytes it saves outweigh "
      "the error it adds)")->check(CLI::Range(2, 16));
  a->min_opt = sub->add_option("--min-neighbors", a->min_neighbors,
      "Fewest points within R for a seed (default bins^2/16)");
  sub->add_option("--training-patches", a->job.training_patches,
      "Patches the dictionary is learned from, drawn over a sample of tiles (default 4096)");
  sub->add_option("--dictionary-iterations", a->job.dictionary_iterations,
      "K-SVD iterations (default 5)");
  sub->add_flag("--grow-dictionary", a->job.grow_dictionary,
      "Add atoms until the dictionary meets the error target (up to --atoms)");
  sub->add_flag("--flat-radius", a->job.flat_radius,
         "In a file of several tiles, patches of sqrt(2) R in the tiles whose surface is flat over "
         "that radius: fewer bits for the same D2 PSNR, a lower ceiling on accuracy there")
      ->excludes(a->radius_opt);
  sub->add_flag("--surface-radius", a->job.surface_radius,
         "In a one-tile file, R up to 4x the density's while sampled height maps follow the points "
         "within --error: a denser scan of a surface costs about what a sparser one does, the error "
         "is met less closely")
      ->excludes(a->radius_opt);
  sub->add_flag("--keep-points", a->job.keep_points,
                "Every input point once, within --max-error of itself (default: the input's LAS scale, which "
                "gives back its coordinates), with its own attributes, exact by default; no patches")
      ->excludes(a->error_opt)
      ->excludes(a->radius_opt)
      ->excludes(a->atoms_opt)
      ->excludes(a->sparsity_opt)
      ->excludes(a->dictionary_bits_opt)
      ->excludes(a->min_opt);
  sub->add_option("--attributes", a->attributes,
                  "Attributes to keep: all (default), none, or names such as intensity,rgb,classification");
  sub->add_option("--attribute-step", a->attribute_steps,
                  "Steps of continuous attributes, e.g. intensity=4,rgb=2,gps_time=1e-4 (defaults: docs/attributes.md)");
  sub->add_option("--columns", a->columns,
                  "XYZ input: zero-based columns of x,y,z or x,y,z,nx,ny,nz (default: from the header line, "
                  "else the first three numbers)");
  sub->add_option("--bbox", a->bbox,
                  "Only the input points inside x0,y0,z0,x1,y1,z1 (a COPC input reads only the octree nodes "
                  "that meet the box); -inf or inf leaves a side open")
      ->delimiter(',')
      ->expected(6);
  sub->add_option("-T,--threads", a->job.threads, "Worker threads (default 0: all cores)")->check(CLI::Range(0, 4096));
  sub->add_option("--memory", a->memory,
      "Memory budget, e.g. 1G or 512M (default 1G); sets tile size and tiles in flight");
  sub->add_option("--tile-points", a->tile_points,
      "Most points per tile, e.g. 500K (default: from --memory, at most 1M)");
  sub->add_option("--tmp", a->job.temp_dir,
      "Directory for the temporary tile buckets and a copy of a piped input (default: beside the output; "
      "$TMPDIR or /tmp when the output is stdout, a pipe or a device)");
  sub->add_flag("--resume", a->job.resume,
                "Resumable: keep a journal of the finished tiles beside the output (OUT.journal) and take the "
                "tiles a journal of the same job holds from it; the output is the same bytes, and the journal is "
                "removed once it is complete");
  sub->add_flag("--progress", a->progress, "Report progress on stderr even when it is not a terminal");
  sub->add_flag("-f,--force", a->force, "Overwrite an existing output");
  sub->add_flag("-q,--quiet", a->quiet, "No progress and no summary on stderr");
#ifdef SSPC_WITH_MPI
  if (streaming::started_by_mpi_launcher()) return [a] { return run_compress_mpi(*a); };
#endif
  return [a] { return run_compress(*a); };
}

}  // namespace sspc::tools
