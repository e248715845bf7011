#include "streaming/tile_reading.hpp"

#include <string>
#include <vector>

#include "engine/codec/dictionary_codec.hpp"
#include "error/error.hpp"
#include "streaming/seed_chunks.hpp"

namespace sspc::streaming {

DecodingContext decoding_context(const io::ContainerReader& reader) {
  DecodingContext c;
  const std::vector<std::uint8_t> parameter_bytes(reader.parameters().begin(), reader.parameters().end());
  c.params = engine::parse_parameters(parameter_bytes);
  // Version 4 tiles carry a radius scale and version 5 ones may hold sensor
  // sweeps; only the parameters say so.
  if ((reader.version() >= 4) != c.params.tile_radius_scales || (reader.version() >= 5) != c.params.direct_sweeps)
    throw Error(ErrorCode::Corrupted, reader.name() + ": parameters blob of another format version than " +
                                          std::to_string(reader.version()));
  c.dictionary =
      engine::decode_dictionary(reader.dictionary(), c.params.bins, c.params.dictionary_bits, c.params.atoms);
  if (c.dictionary.cols() != c.params.atoms)
    throw Error(ErrorCode::Corrupted, reader.name() + ": dictionary holds " +
                                          std::to_string(c.dictionary.cols()) + " atoms, parameters say " +
                                          std::to_string(c.params.atoms));
  return c;
}

engine::TileDecoder open_tile(const io::ContainerReader& reader, const DecodingContext& context,
                              std::size_t t, std::optional<double> spacing) {
  const std::string where = reader.name() + ": tile " + std::to_string(t);
  const std::vector<std::uint8_t> payload = reader.read_tile_payload(t);
  engine::TileDecoder decoder(context.params, context.dictionary, payload, where, spacing);
  const io::TileIndexEntry& entry = reader.tile(t);
  if (decoder.header().region_min != entry.bbox_min || decoder.header().region_max != entry.bbox_max)
    throw Error(ErrorCode::Corrupted, where + ": region in the tile differs from the index");
  return decoder;
}

std::vector<std::vector<double>> decode_tile_points(engine::TileDecoder& decoder) {
  const std::size_t n = decoder.seed_count();
  for_seed_chunks(n, [&](std::size_t, std::size_t b, std::size_t e) { decoder.rebuild_patches(b, e); });
  decoder.prepare_sampling();
  std::vector<std::vector<double>> parts(seed_chunk_count(n));
  for_seed_chunks(n, [&](std::size_t c, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) decoder.sample(i, parts[c]);
  });
  if (decoder.direct_point_count() > 0) decoder.direct_points(parts.emplace_back());
  return parts;
}

}  // namespace sspc::streaming
