#include "streaming/decompressor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "engine/codec/tile_decoder.hpp"
#include "io/container_reader.hpp"
#include "error/error.hpp"
#include "io/ply_writer.hpp"

namespace sspc::streaming {

namespace {

constexpr std::size_t kSeedChunk = 64;

// Chunks are fixed-size so that the order of the output is fixed too.
std::vector<double> decode_tile_points(engine::TileDecoder& decoder) {
  const std::size_t n = decoder.seed_count();
  const std::size_t chunks = (n + kSeedChunk - 1) / kSeedChunk;
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
    decoder.rebuild_patches(c * kSeedChunk, std::min(n, (c + 1) * kSeedChunk));
  });
  decoder.prepare_sampling();
  std::vector<std::vector<double>> parts(chunks);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
    for (std::size_t i = c * kSeedChunk; i < std::min(n, (c + 1) * kSeedChunk); ++i)
      decoder.sample(i, parts[c]);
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
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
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
    engine::TileDecoder decoder(params, dictionary, payload, reader.header().origin,
                                options.input + ": tile " + std::to_string(t));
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
