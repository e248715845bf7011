#include "streaming/compressor.hpp"

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include <tbb/parallel_pipeline.h>

#include "engine/codec/tile_decoder.hpp"
#include "engine/codec/tile_encoder.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "error/error.hpp"
#include "io/container_writer.hpp"
#include "io/multi_file_reader.hpp"
#include "io/source_metadata.hpp"
#include "streaming/dictionary_pass.hpp"
#include "streaming/free_memory.hpp"
#include "streaming/kept_tiles.hpp"
#include "streaming/seed_chunks.hpp"
#include "streaming/tile_attributes.hpp"
#include "streaming/tile_reading.hpp"
#include "streaming/tile_bucketer.hpp"

namespace sspc::streaming {

namespace {

// Halo margin over the radius the first points of the file suggest: the
// sampled tiles may be a little sparser.
constexpr double kHaloMargin = 1.5;
// Enough for a density estimate; few enough that its k-d tree is cheap
// next to the tiles'.
constexpr std::size_t kProbePoints = std::size_t{1} << 17;

std::string temp_parent(const CompressOptions& options) {
  if (!options.temp_dir.empty()) return options.temp_dir;
  const std::filesystem::path parent = std::filesystem::path(options.output).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

double halo_from_probe(const io::PointBlock& probe, const CompressOptions& options) {
  if (options.codec.radius) return *options.codec.radius;
  if (probe.size() == 0) return 0;
  const engine::PointKdTree tree(probe.xyz);
  try {
    return kHaloMargin * engine::derive_parameters(engine::estimate_spacing(tree), options.codec).radius;
  } catch (const Error& e) {
    throw Error(e.code(), io::scene_label(options.inputs) + ": " + e.what());
  }
}

TileBuckets bucket(const CompressOptions& options, const ResourcePlan& plan) {
  BucketingOptions b;
  b.inputs = options.inputs;
  b.temp_dir = temp_parent(options);
  b.target_points = options.tile_points ? options.tile_points : plan.tile_points;
  b.halo_for = [&](const io::PointBlock& probe) { return halo_from_probe(probe, options); };
  b.probe_points = kProbePoints;
  b.attributes = options.attributes;
  b.crop = options.crop;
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

struct CodedTile {
  engine::EncodedTile encoded;
  std::vector<std::uint8_t> attribute_section;
  engine::TileHeader header;
  std::uint64_t own_points = 0;
  std::size_t seeds = 0;
  std::size_t uncovered = 0;
};

CodedTile coded(KeptTile kept) {
  CodedTile c;
  c.encoded.payload = std::move(kept.payload);
  c.encoded.direct_points = kept.points;
  c.attribute_section = std::move(kept.attribute_section);
  c.header = kept.header;
  c.own_points = kept.points;
  return c;
}

// What the reading stage hands to the coding stage: a tile's points, or a
// tile the dictionary pass already prepared.
struct TileWork {
  TilePoints points;
  std::unique_ptr<TileEncoding> ready;
};

// How each tile's patch radius is chosen: the container's everywhere, or
// per tile from its density (and, with grow_where_flat, its flatness).
struct RadiusRule {
  bool per_tile = false;
  bool grow_where_flat = false;
};

class TileCoder {
 public:
  // sample: the dictionary pass, whose prepared tiles are taken over;
  // none for kept points.
  TileCoder(TileBuckets& buckets, const CloudFrame& frame, DictionaryPass* sample,
            const engine::CodecParameters& params, const engine::BatchOmp& omp, RadiusRule rule,
            const std::vector<io::StoredAttribute>& attributes)
      : buckets_(buckets), frame_(frame), sample_(sample), params_(params), omp_(omp), rule_(rule),
        attributes_(attributes) {}

  // Serial: the kept tile, or the tile's buckets read from disk.
  std::shared_ptr<TileWork> open(std::size_t tile) {
    auto work = std::make_shared<TileWork>();
    if (sample_) work->ready = sample_->take(tile);
    // Without a dictionary pass, a cloud held in memory is handed over here.
    if (!work->ready) work->points = sample_ ? load_tile(buckets_, tile) : take_tile(buckets_, tile);
    return work;
  }

  // Parallel: everything else (the grid too), the tile's own stages in
  // parallel as well.
  CodedTile code(TileWork& work) const {
    if (params_.kept_points) return coded(code_kept_tile(work.points, frame_, params_, attributes_));
    std::unique_ptr<TileEncoding> t = std::move(work.ready);
    if (!t) t = std::make_unique<TileEncoding>(std::move(work.points), frame_);
    if (!t->prepared()) t->prepare(params_, rule_.per_tile ? t->radius_scale(params_, rule_.grow_where_flat) : 0);
    CodedTile c;
    c.encoded = t->code(omp_, params_);
    c.header = t->header();
    c.own_points = t->points().own;
    c.seeds = c.encoded.seeds;  // refused patches left out
    c.uncovered = t->uncovered();
    if (!attributes_.empty())
      c.attribute_section = code_attributes(c.encoded.payload, t->points().points, t->points().own);
    return c;
  }

 private:
  TileBuckets& buckets_;
  const CloudFrame& frame_;
  DictionaryPass* sample_;
  const engine::CodecParameters& params_;
  // The attributes on the points the decoder will make of `payload`.
  std::vector<std::uint8_t> code_attributes(std::span<const std::uint8_t> payload, const io::PointBlock& input,
                                            std::size_t own) const {
    engine::TileDecoder decoder(params_, omp_.dictionary(), payload, buckets_.directory() + ": own tile");
    std::vector<double> decoded;
    for (const std::vector<double>& part : decode_tile_points(decoder)) decoded.insert(decoded.end(), part.begin(), part.end());
    return encode_tile_attributes(attributes_, decoded, input, own);
  }

  const engine::BatchOmp& omp_;
  RadiusRule rule_;
  const std::vector<io::StoredAttribute>& attributes_;
};

void report_progress(const CompressOptions& o, const char* stage, std::uint64_t tiles_done,
                     std::uint64_t tiles_total, std::uint64_t points_done, std::uint64_t points_total) {
  if (o.progress) o.progress({stage, tiles_done, tiles_total, points_done, points_total, 0, 0});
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

}  // namespace

CompressionReport compress_file(const CompressOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const ResourcePlan plan = plan_resources(options.memory_budget, options.threads);
  tbb::task_arena arena = worker_arena(plan.threads);
  CompressionReport report;
  report_progress(options, "bucketing", 0, 0, 0, 0);
  // Pass 1's reads run on the job's threads too.
  TileBuckets buckets = arena.execute([&] { return bucket(options, plan); });
  report.points_in = buckets.point_count();
  report.dropped_non_finite = buckets.dropped_non_finite();
  CloudFrame frame;
  engine::CodecParameters params;
  engine::EncodedDictionary dictionary;
  std::optional<DictionaryPass> sample;
  const std::vector<std::size_t> tiles = occupied_tiles(buckets);
  if (options.keep_points) {
    const KeptLattice lattice = kept_lattice(options.codec.max_error, buckets.metadata(), buckets.bbox_min(),
                                             io::scene_label(options.inputs));
    frame = kept_frame(lattice, buckets.bbox_min(), buckets.bbox_max());
    params = kept_parameters(lattice);
    dictionary = unused_dictionary(params);
  } else {
    frame = cloud_frame(buckets);
    DictionaryPassOptions dp;
    dp.codec = options.codec;
    dp.training_patches = options.training_patches;
    dp.iterations = options.dictionary_iterations;
    dp.grow = options.grow_dictionary;
    // The sample tiles are read on the job's threads.
    arena.execute([&] { sample.emplace(buckets, frame, dp); });
    report_progress(options, "dictionary", 0, tiles.size(), 0, report.points_in);
    arena.execute([&] {
      try {
        params = sample->derive_parameters();
      } catch (const Error& e) {
        throw Error(e.code(), io::scene_label(options.inputs) + ": " + e.what());
      }
      dictionary = sample->learn(params, report.dictionary_rms);
    });
    // The stored atom count is what the decoder checks the blob against.
    params.atoms = static_cast<int>(dictionary.atoms.cols());
    params.sparsity = std::min(params.sparsity, params.atoms);
  }
  const engine::BatchOmp omp(dictionary.atoms);

  const std::vector<std::uint8_t> parameter_bytes = engine::serialize_parameters(params);
  const std::vector<std::uint8_t> metadata = io::serialize_source_metadata(buckets.metadata());
  report.attributes = plan_attributes(buckets.attribute_fields(), buckets.attribute_peaks(), options.attribute_steps,
                                      options.keep_points);
  report.dropped_fields = buckets.dropped_fields();
  report.notes = buckets.notes();
  const std::vector<std::uint8_t> attribute_blob =
      report.attributes.empty() ? std::vector<std::uint8_t>{} : io::serialize_attribute_blob(report.attributes);
  io::ContainerWriter writer(options.output, container_header(buckets, frame, params), parameter_bytes,
                             dictionary.bytes, metadata, attribute_blob);
  // A given radius is the user's; one tile has the radius of its own density
  // (growing it where flat gained on two one-tile scans and lost far more
  // on a third: docs/results.md).
  RadiusRule rule;
  rule.per_tile = !options.codec.radius && buckets.tile_count() > 1;
  rule.grow_where_flat = options.flat_radius;
  TileCoder coder(buckets, frame, sample ? &*sample : nullptr, params, omp, rule, report.attributes);
  report_progress(options, "coding", 0, tiles.size(), 0, report.points_in);
  std::size_t next = 0;
  std::uint64_t points_done = 0;
  arena.execute([&] {
    tbb::parallel_pipeline(
        plan.tokens,
        tbb::make_filter<void, std::shared_ptr<TileWork>>(
            tbb::filter_mode::serial_in_order,
            [&](tbb::flow_control& fc) -> std::shared_ptr<TileWork> {
              if (next == tiles.size()) {
                fc.stop();
                return nullptr;
              }
              return coder.open(tiles[next++]);
            }) &
            tbb::make_filter<std::shared_ptr<TileWork>, std::shared_ptr<CodedTile>>(
                tbb::filter_mode::parallel,
                [&](std::shared_ptr<TileWork> work) {
                  // The tile's points and patches are gone before the writer waits.
                  return std::make_shared<CodedTile>(coder.code(*work));
                }) &
            tbb::make_filter<std::shared_ptr<CodedTile>, void>(
                tbb::filter_mode::serial_in_order, [&](const std::shared_ptr<CodedTile>& c) {
              writer.append_tile(c->encoded.payload, c->header.region_min, c->header.region_max,
                                 c->own_points, static_cast<std::uint32_t>(c->seeds),
                                 static_cast<std::uint32_t>(c->encoded.direct_points), c->attribute_section);
              report.attribute_bytes += c->attribute_section.size() + (c->attribute_section.empty() ? 0 : 12);
              report.seeds += c->seeds;
              report.direct_points += c->encoded.direct_points;
              report.swept_points += c->encoded.swept_points;
              report.uncovered += c->uncovered;
              for (int s = 0; s < engine::kTileStreamCount; ++s) report.stream_bytes[s] += c->encoded.stream_bytes[s];
              points_done += c->own_points;
              return_free_memory(writer.tile_count());
              report_progress(options, "coding", writer.tile_count(), tiles.size(), points_done,
                              report.points_in);
            }));
  });
  writer.commit();

  report.tiles = writer.tile_count();
  report.bytes = writer.bytes_written();
  report.dictionary_bytes = dictionary.bytes.size();
  report.params = params;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace sspc::streaming
