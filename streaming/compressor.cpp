#include "streaming/compressor.hpp"

#include <chrono>


#include "engine/codec/analytic_atoms.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "engine/codec/tile_encoder.hpp"
#include "error/error.hpp"
#include "engine/dictionary/ksvd.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "io/container_writer.hpp"
#include "streaming/cloud_loader.hpp"
#include "streaming/seed_chunks.hpp"

namespace sspc::streaming {

namespace {

engine::EncodedDictionary learn(const engine::TileEncoder& encoder,
                                const engine::CodecParameters& params,
                                const CompressOptions& options, double& rms) {
  const Eigen::MatrixXd signals = encoder.training_signals(options.training_patches);
  const Eigen::MatrixXd initial = engine::analytic_atoms(engine::RadialGrid(params.bins, params.radius));
  engine::KsvdOptions ksvd;
  ksvd.atoms = params.atoms;
  ksvd.sparsity = params.sparsity;
  ksvd.iterations = options.dictionary_iterations;
  ksvd.target_rms = params.omp_error;
  ksvd.grow = options.grow_dictionary;
  ksvd.max_atoms = params.atoms;
  ksvd.grow_target_rms = params.omp_error;
  Eigen::MatrixXd atoms;
  if (signals.cols() > 0) {
    engine::KsvdResult result = engine::learn_dictionary(signals, ksvd, &initial);
    atoms = std::move(result.dictionary);
    rms = result.rms;
  }
  // Too few patches to learn from: the analytic atoms alone.
  if (atoms.cols() == 0) atoms = initial;
  return engine::encode_dictionary(atoms, params.bins, params.dictionary_bits);
}

}  // namespace

CompressionReport compress_file(const CompressOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  tbb::task_arena arena = worker_arena(options.threads);
  CompressionReport report;
  LoadedCloud cloud = load_cloud(options.input);
  report.points_in = cloud.points.size();
  report.dropped_non_finite = cloud.dropped_non_finite;

  const engine::PointKdTree tree(cloud.points.xyz);
  engine::CodecParameters params;
  try {
    params = engine::derive_parameters(engine::estimate_spacing(tree), options.codec);
  } catch (const Error& e) {
    throw Error(e.code(), options.input + ": " + e.what());
  }
  engine::TileHeader tile;
  tile.origin = cloud.bbox_min;
  for (int a = 0; a < 3; ++a) {
    tile.region_min[a] = cloud.bbox_min[a] - params.radius;
    tile.region_max[a] = cloud.bbox_max[a] + params.radius;
  }
  engine::TileEncoder encoder(params, {tree, cloud.points.normals, tile});
  report.seeds = encoder.select_seeds();
  report.uncovered = encoder.uncovered_points();
  arena.execute([&] {
    for_seed_chunks(report.seeds, [&](std::size_t, std::size_t b, std::size_t e) { encoder.build_patches(b, e); });
  });
  engine::EncodedDictionary dictionary = learn(encoder, params, options, report.dictionary_rms);
  // The stored atom count is what the decoder checks the blob against.
  params.atoms = static_cast<int>(dictionary.atoms.cols());
  params.sparsity = std::min(params.sparsity, params.atoms);
  const engine::BatchOmp omp(dictionary.atoms);
  arena.execute([&] {
    for_seed_chunks(report.seeds, [&](std::size_t, std::size_t b, std::size_t e) { encoder.code_patches(omp, b, e); });
  });
  const engine::EncodedTile encoded = encoder.finish();

  io::ContainerHeader header;
  header.origin = cloud.bbox_min;
  header.scale = params.seed_step;
  header.bbox_min = cloud.bbox_min;
  header.bbox_max = cloud.bbox_max;
  header.input_point_count = cloud.declared_points;
  const std::vector<std::uint8_t> parameter_bytes = engine::serialize_parameters(params);
  io::ContainerWriter writer(options.output, header, parameter_bytes, dictionary.bytes);
  writer.append_tile(encoded.payload, tile.region_min, tile.region_max, report.points_in,
                     static_cast<std::uint32_t>(report.seeds));
  writer.commit();

  report.bytes = writer.bytes_written();
  report.dictionary_bytes = dictionary.bytes.size();
  report.stream_bytes = encoded.stream_bytes;
  report.params = params;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace sspc::streaming
