#include "streaming/container_check.hpp"

#include <optional>

#include <tbb/parallel_for.h>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "engine/codec/tile_decoder.hpp"
#include "error/error.hpp"
#include "io/container_reader.hpp"
#include "io/source_metadata.hpp"
#include "streaming/seed_chunks.hpp"

namespace sspc::streaming {

namespace {

struct TileVerdict {
  std::uint64_t seeds = 0;
  std::string problem;
};

TileVerdict check_tile(const io::ContainerReader& reader, const engine::CodecParameters& params,
                       const Eigen::MatrixXd& dictionary, std::size_t t) {
  TileVerdict v;
  const std::string context = reader.name() + ": tile " + std::to_string(t);
  try {
    const std::vector<std::uint8_t> payload = reader.read_tile_payload(t);
    const engine::TileDecoder decoder(params, dictionary, payload, context);
    const io::TileIndexEntry& entry = reader.tile(t);
    if (decoder.header().region_min != entry.bbox_min || decoder.header().region_max != entry.bbox_max)
      throw Error(ErrorCode::Corrupted, context + ": region in the tile differs from the index");
    if (decoder.seed_count() != entry.seed_count)
      throw Error(ErrorCode::Corrupted, context + ": " + std::to_string(decoder.seed_count()) +
                                            " seeds, the index says " + std::to_string(entry.seed_count));
    v.seeds = decoder.seed_count();
  } catch (const Error& e) {
    if (e.code() == ErrorCode::Io) throw;
    v.problem = e.what();
  }
  return v;
}

}  // namespace

ContainerCheck check_container(const std::string& path, int threads) {
  ContainerCheck check;
  std::optional<io::ContainerReader> reader;
  engine::CodecParameters params;
  Eigen::MatrixXd dictionary;
  try {
    reader.emplace(io::ContainerReader::open_file(path));
    const std::vector<std::uint8_t> bytes(reader->parameters().begin(), reader->parameters().end());
    params = engine::parse_parameters(bytes);
    dictionary = engine::decode_dictionary(reader->dictionary(), params.bins, params.dictionary_bits, params.atoms);
    if (!reader->metadata().empty()) io::parse_source_metadata(reader->metadata(), reader->name());
  } catch (const Error& e) {
    if (e.code() == ErrorCode::Io) throw;
    check.file_problem = e.what();
    return check;
  }
  check.tiles = reader->tile_count();
  std::vector<TileVerdict> verdicts(check.tiles);
  tbb::task_arena arena = worker_arena(threads);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, check.tiles,
                      [&](std::size_t t) { verdicts[t] = check_tile(*reader, params, dictionary, t); });
  });
  for (std::size_t t = 0; t < check.tiles; ++t) {
    check.seeds += verdicts[t].seeds;
    if (!verdicts[t].problem.empty()) check.bad_tiles.push_back({t, verdicts[t].problem});
  }
  return check;
}

}  // namespace sspc::streaming
