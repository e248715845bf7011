#include "streaming/decompressor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>


#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "engine/codec/tile_decoder.hpp"
#include "io/container_reader.hpp"
#include "error/error.hpp"
#include "io/ply_writer.hpp"
#include "streaming/seed_chunks.hpp"

namespace sspc::streaming {

namespace {

std::vector<double> decode_tile_points(engine::TileDecoder& decoder) {
  const std::size_t n = decoder.seed_count();
  for_seed_chunks(n, [&](std::size_t, std::size_t b, std::size_t e) { decoder.rebuild_patches(b, e); });
  decoder.prepare_sampling();
  std::vector<std::vector<double>> parts(seed_chunk_count(n));
  for_seed_chunks(n, [&](std::size_t c, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) decoder.sample(i, parts[c]);
  });
  std::size_t total = 0;
  for (const auto& p : parts) total += p.size();
  std::vector<double> xyz;
  xyz.reserve(total);
  for (const auto& p : parts) xyz.insert(xyz.end(), p.begin(), p.end());
  return xyz;
}

// Float output keeps the codec's accuracy unless coordinates are large
// (geo-referenced): then doubles.
bool needs_double(const io::ContainerHeader& h, double accuracy) {
  double magnitude = 0;
  for (int a = 0; a < 3; ++a)
    magnitude = std::max({magnitude, std::abs(h.bbox_min[a]), std::abs(h.bbox_max[a])});
  return magnitude * 1.2e-7 > 0.01 * accuracy;
}

}  // namespace

DecompressionReport decompress_file(const DecompressOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  tbb::task_arena arena = worker_arena(options.threads);
  const io::ContainerReader reader = io::ContainerReader::open_file(options.input);
  const std::vector<std::uint8_t> parameter_bytes(reader.parameters().begin(), reader.parameters().end());
  const engine::CodecParameters params = engine::parse_parameters(parameter_bytes);
  const Eigen::MatrixXd dictionary =
      engine::decode_dictionary(reader.dictionary(), params.bins, params.dictionary_bits, params.atoms);
  if (dictionary.cols() != params.atoms)
    throw Error(ErrorCode::Corrupted, options.input + ": dictionary holds " +
                                          std::to_string(dictionary.cols()) + " atoms, parameters say " +
                                          std::to_string(params.atoms));
  DecompressionReport report;
  report.tiles = reader.tile_count();
  std::vector<double> xyz;
  for (std::size_t t = 0; t < reader.tile_count(); ++t) {
    const std::vector<std::uint8_t> payload = reader.read_tile_payload(t);
    engine::TileDecoder decoder(params, dictionary, payload, options.input + ": tile " + std::to_string(t));
    report.seeds += decoder.seed_count();
    std::vector<double> points;
    arena.execute([&] { points = decode_tile_points(decoder); });
    if (xyz.empty()) xyz = std::move(points);
    else xyz.insert(xyz.end(), points.begin(), points.end());
  }
  report.points_out = xyz.size() / 3;
  io::PlyWriterOptions ply;
  ply.double_precision = needs_double(reader.header(), params.target_error);
  io::PlyWriter writer(options.output, report.points_out, ply);
  io::PointBlock block;
  block.xyz = std::move(xyz);
  writer.write(block);
  writer.commit();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace sspc::streaming
