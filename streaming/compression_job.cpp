#include "streaming/compression_job.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <filesystem>
#include <system_error>
#include <type_traits>

#include "engine/geometry/spacing_estimator.hpp"
#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/checksum.hpp"
#include "io/container_writer.hpp"
#include "io/multi_file_reader.hpp"
#include "io/source_metadata.hpp"
#include "streaming/kept_tiles.hpp"
#include "streaming/tile_attributes.hpp"

namespace sspc::streaming {

namespace {

// Halo margin over the radius the probe suggests: the sampled tiles may be
// a little sparser.
constexpr double kHaloMargin = 1.5;
// Enough for a density estimate; few enough that its k-d tree is cheap
// next to the tiles'.
constexpr std::size_t kProbePoints = std::size_t{1} << 17;

std::string temp_parent(const CompressOptions& options) {
  if (!options.temp_dir.empty()) return options.temp_dir;
  const std::filesystem::path parent = std::filesystem::path(options.output).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

double halo_from_probe(const PointProbe& probe, const CompressOptions& options) {
  if (options.codec.radius) return *options.codec.radius;
  if (probe.points.size() == 0) return 0;
  const engine::PointKdTree tree(probe.points.xyz);
  try {
    const engine::SpacingEstimate whole = engine::whole_from_share(engine::estimate_spacing(tree), probe.kept_fraction);
    return kHaloMargin * engine::derive_parameters(whole, options.codec).radius;
  } catch (const Error& e) {
    throw Error(e.code(), io::scene_label(options.inputs) + ": " + e.what());
  }
}

TileBuckets bucket(const CompressOptions& options, const ResourcePlan& plan, const BucketingGroup* group) {
  BucketingOptions b;
  b.group = group;
  b.inputs = options.inputs;
  b.temp_dir = temp_parent(options);
  b.target_points = options.tile_points ? options.tile_points : plan.tile_points;
  b.halo_for = [&](const PointProbe& probe) { return halo_from_probe(probe, options); };
  b.probe_points = kProbePoints;
  b.attributes = options.attributes;
  b.crop = options.crop;
  b.xyz_columns = options.xyz_columns;
  b.halo_points = !options.keep_points;
  b.exact_coordinates = options.keep_points;
  // Points over all three reads, so the time left spans the whole pass.
  if (options.progress && options.inputs.size() > 1)
    b.progress = [&options](int read, const io::ReadProgress& p) {
      ProgressEvent e;
      e.stage = "bucketing";
      e.points_done = static_cast<std::uint64_t>(read - 1) * p.points_total + p.points_done;
      e.points_total = 3 * p.points_total;
      e.files_done = p.files_done;
      e.files_total = p.files_total;
      options.progress(e);
    };
  return bucket_points(b);
}

CloudFrame cloud_frame(const TileBuckets& buckets) {
  CloudFrame f;
  f.bbox_min = buckets.bbox_min();
  f.bbox_max = buckets.bbox_max();
  // Every region reaches at most R <= halo below the box.
  for (int a = 0; a < 3; ++a) f.origin[a] = f.bbox_min[a] - buckets.halo();
  f.halo = buckets.halo();
  return f;
}

void report_progress(const CompressOptions& o, const char* stage, std::uint64_t tiles_total,
                     std::uint64_t points_total) {
  if (o.progress) o.progress(progress_of(stage, 0, tiles_total, 0, points_total));
}

io::ContainerHeader container_header(const TileBuckets& buckets, const CloudFrame& frame,
                                     const engine::CodecParameters& params) {
  io::ContainerHeader h;
  h.origin = frame.origin;
  h.scale = params.seed_step;
  h.bbox_min = frame.bbox_min;
  h.bbox_max = frame.bbox_max;
  h.input_point_count = buckets.point_count() + buckets.dropped_non_finite();
  return h;
}

class KeyHash {
 public:
  template <class T>
  void add(T value) {
    static_assert(std::is_arithmetic_v<T>);
    std::uint8_t bytes[sizeof(T)];
    io::store_le<T>(bytes, value);
    hash_.update(bytes);
  }
  void add_bytes(std::span<const std::uint8_t> bytes) {
    add<std::uint64_t>(bytes.size());
    hash_.update(bytes);
  }
  std::uint64_t digest() const { return hash_.digest(); }

 private:
  io::Xxh64 hash_;
};

// Everything a tile's bytes depend on: the header and blobs (parameters,
// dictionary, attributes), the layout and its counts (which follow the
// input points and the tile size), the radius rule, and each input's size
// and time of change, for an edit that would leave all those unchanged.
std::uint64_t journal_key(const PreparedCompression& job, const CompressOptions& options) {
  KeyHash k;
  k.add_bytes(io::encode_container_head(options.output, job.header, job.parameters, job.dictionary, job.metadata,
                                  job.attribute_blob));
  k.add<std::uint64_t>(job.tiles.size());
  for (std::size_t tile : job.tiles) {
    const TileBox box = job.buckets.tile_box(tile);
    k.add<std::uint64_t>(tile);
    for (int a = 0; a < 3; ++a) {
      k.add(box.min[a]);
      k.add(box.max[a]);
    }
    k.add(job.buckets.counts(tile).own);
    k.add(job.buckets.counts(tile).halo);
  }
  k.add<std::uint8_t>(job.context.rule.per_tile);
  k.add<std::uint8_t>(job.context.rule.grow_where_flat);
  k.add(job.context.params.radius_growth.factor);
  std::vector<std::string> inputs = options.inputs;
  std::sort(inputs.begin(), inputs.end());
  for (const std::string& in : inputs) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(in, ec);
    k.add<std::uint64_t>(ec ? 0 : size);
    const auto time = std::filesystem::last_write_time(in, ec);
    k.add<std::int64_t>(ec ? 0 : static_cast<std::int64_t>(time.time_since_epoch().count()));
  }
  return k.digest();
}

// With fewer patches than this over the whole cloud, self-similarity has
// nothing to work with: the dictionary alone outweighs the patches it
// would serve (on a 1,065-point airborne file, 7 patches and a 1.3 KB
// dictionary, 23 % of the file, for a D1 error of 64 ft).
constexpr double kMinPatches = 64;

// A cloud held in memory (one tile), with no error, bound or radius given,
// that the sample finds too sparse for patches: kept points code it
// instead, each point within the bound this returns (the coordinate step a
// LAS file declares, else the error the parameters chose). None otherwise.
std::optional<double> kept_instead_of_patches(const PreparedCompression& job, const CompressOptions& options,
                                              const engine::CodecParameters& params) {
  const engine::CodecOptions& c = options.codec;
  if (job.buckets.tile_count() != 1 || c.error || c.max_error || c.radius ||
      job.sample->expected_patches() >= kMinPatches)
    return std::nullopt;
  const double quantum = coordinate_quantum(job.buckets.metadata());
  return quantum > 0 ? quantum : params.target_error;
}

std::string kept_instead_note(const PreparedCompression& job, const CompressOptions& options, double bound) {
  const bool step = coordinate_quantum(job.buckets.metadata()) > 0;
  char text[400];
  std::snprintf(text, sizeof text,
                "%s: only %llu surface patches fit this cloud, too few to learn from: every point is kept "
                "within %.6g (%s) instead, as --keep-points does; give --error to resample it",
                io::scene_label(options.inputs).c_str(),
                static_cast<unsigned long long>(job.sample->sample_seeds()), bound,
                step ? "its coordinate step" : "the error measured on it");
  return text;
}

}  // namespace

TileBuckets bucket_input(const CompressOptions& options, const ResourcePlan& plan, tbb::task_arena& arena,
                         const BucketingGroup* group) {
  if (options.progress) options.progress(progress_of("bucketing", 0, 0, 0, 0));
  // Pass 1's reads run on the job's threads too.
  return arena.execute([&] { return bucket(options, plan, group); });
}

std::unique_ptr<PreparedCompression> prepare_compression(const CompressOptions& options, const ResourcePlan& plan,
                                                         tbb::task_arena& arena) {
  return prepare_compression(options, arena, bucket_input(options, plan, arena, nullptr));
}

std::unique_ptr<PreparedCompression> prepare_compression(const CompressOptions& options, tbb::task_arena& arena,
                                                         TileBuckets pass1) {
  auto job = std::make_unique<PreparedCompression>(std::move(pass1));
  TileBuckets& buckets = job->buckets;
  CompressionReport& report = job->report;
  report.points_in = buckets.point_count();
  report.dropped_non_finite = buckets.dropped_non_finite();
  CloudFrame& frame = job->context.frame;
  engine::CodecParameters& params = job->context.params;
  engine::EncodedDictionary dictionary;
  job->tiles = occupied_tiles(buckets);
  bool keep_points = options.keep_points;
  std::optional<double> kept_bound = options.codec.max_error;
  if (!keep_points) {
    frame = cloud_frame(buckets);
    DictionaryPassOptions dp;
    dp.codec = options.codec;
    dp.training_patches = options.training_patches;
    dp.iterations = options.dictionary_iterations;
    dp.grow = options.grow_dictionary;
    dp.surface_radius = options.surface_radius;
    // The sample tiles are read on the job's threads.
    arena.execute([&] { job->sample.emplace(buckets, frame, dp); });
    report_progress(options, "dictionary", job->tiles.size(), report.points_in);
    arena.execute([&] {
      try {
        params = job->sample->derive_parameters();
      } catch (const Error& e) {
        throw Error(e.code(), io::scene_label(options.inputs) + ": " + e.what());
      }
      dictionary = job->sample->learn(params, report.dictionary_rms);
    });
    // The stored atom count is what the decoder checks the blob against.
    params.atoms = static_cast<int>(dictionary.atoms.cols());
    params.dictionary_bits = dictionary.bits;
    params.sparsity = std::min(params.sparsity, params.atoms);
    if (const std::optional<double> bound = kept_instead_of_patches(*job, options, params)) {
      report.notes.push_back(kept_instead_note(*job, options, *bound));
      job->sample->hand_back();
      job->sample.reset();
      keep_points = true;
      kept_bound = bound;
    }
  }
  if (keep_points) {
    const KeptLattice lattice = kept_lattice(kept_bound, buckets.metadata(), buckets.bbox_min(),
                                             io::scene_label(options.inputs));
    frame = kept_frame(lattice, buckets.bbox_min(), buckets.bbox_max());
    params = kept_parameters(lattice);
    dictionary = unused_dictionary(params);
  }
  job->context.atoms = dictionary.atoms;
  job->parameters = engine::serialize_parameters(params);
  job->dictionary = std::move(dictionary.bytes);
  // What the reader could not keep goes in the file too: `info` says so
  // long after this run's warning has scrolled away.
  io::SourceMetadata metadata = buckets.metadata();
  metadata.not_kept = buckets.dropped_fields();
  job->metadata = io::serialize_source_metadata(metadata);
  report.attributes = plan_attributes(buckets.attribute_fields(), buckets.attribute_peaks(), options.attribute_steps,
                                      keep_points);
  job->context.attributes = report.attributes;
  report.dropped_fields = buckets.dropped_fields();
  report.notes.insert(report.notes.begin(), buckets.notes().begin(), buckets.notes().end());
  if (!report.attributes.empty()) job->attribute_blob = io::serialize_attribute_blob(report.attributes);
  job->header = container_header(buckets, frame, params);
  // A given radius is the user's; one tile has the radius of its own density
  // (growing it where flat gained on two one-tile scans and lost far more
  // on a third: docs/results.md).
  job->context.rule.per_tile = !options.codec.radius && buckets.tile_count() > 1;
  job->context.rule.grow_where_flat = options.flat_radius;
  report.dictionary_bytes = job->dictionary.size();
  report.params = params;
  job->journal_key = journal_key(*job, options);
  return job;
}

bool dictionary_waits_for_tiles(std::size_t tiles, const engine::CodecParameters& params) {
  return tiles == 1 && !params.kept_points;
}

void leave_out_dictionary(PreparedCompression& job, CompressionReport& report) {
  engine::CodecParameters& params = job.context.params;
  params.atoms = 1;
  params.sparsity = 1;
  engine::EncodedDictionary dictionary = unused_dictionary(params);
  job.context.atoms = dictionary.atoms;
  job.parameters = engine::serialize_parameters(params);
  job.dictionary = std::move(dictionary.bytes);
  for (CompressionReport* r : {&job.report, &report}) {
    r->params = params;
    r->dictionary_bytes = job.dictionary.size();
  }
}

TileLoader bucket_loader(PreparedCompression& job) {
  // Without a dictionary pass, a cloud held in memory is handed over here.
  if (job.sample) return [&job](std::size_t tile) { return load_tile(job.buckets, tile); };
  return [&job](std::size_t tile) { return take_tile(job.buckets, tile); };
}

void count_tile(CompressionReport& report, const FinishedTile& f) {
  report.attribute_bytes += f.attribute_section.size() + (f.attribute_section.empty() ? 0 : 12);
  report.seeds += f.seeds;
  report.direct_points += f.direct_points;
  report.swept_points += f.swept_points;
  report.uncovered += f.uncovered;
  report.achieved.add(f.achieved);
  for (int s = 0; s < engine::kTileStreamCount; ++s) report.stream_bytes[s] += f.stream_bytes[s];
}

}  // namespace sspc::streaming
