#include "streaming/tile_reading.hpp"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "engine/codec/dictionary_codec.hpp"
#include "error/error.hpp"
#include "streaming/seed_chunks.hpp"

namespace sspc::streaming {

engine::CodecParameters file_parameters(const io::ContainerReader& reader) {
  try {
    return engine::parse_parameters(std::vector<std::uint8_t>(reader.parameters().begin(), reader.parameters().end()));
  } catch (const Error& e) {
    throw Error(e.code(), reader.name() + ": " + e.what());
  }
}

DecodingContext decoding_context(const io::ContainerReader& reader) {
  DecodingContext c;
  c.params = file_parameters(reader);
  // Version 4 tiles carry a radius scale and version 5 ones may hold sensor
  // sweeps; only the parameters say so.
  if ((reader.version() >= 4) != c.params.tile_radius_scales || (reader.version() >= 5) != c.params.direct_sweeps)
    throw Error(ErrorCode::Corrupted, reader.name() + ": parameters blob of another format version than " +
                                          std::to_string(reader.version()));
  c.dictionary =
      engine::decode_dictionary(reader.dictionary(), c.params.bins, c.params.dictionary_bits, c.params.atoms,
                                engine::dictionary_layout(c.params));
  if (c.dictionary.cols() != c.params.atoms)
    throw Error(ErrorCode::Corrupted, reader.name() + ": dictionary holds " +
                                          std::to_string(c.dictionary.cols()) + " atoms, parameters say " +
                                          std::to_string(c.params.atoms));
  return c;
}

namespace {

std::string shown(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

DensityRequest checked_density(std::optional<double> spacing, std::optional<double> points_per_unit_area) {
  if (spacing && points_per_unit_area)
    throw Error(ErrorCode::InvalidArgument,
                "a spacing and a density (points per unit area) are two ways to ask for a density: give one of them");
  if (points_per_unit_area && !(*points_per_unit_area > 0 && std::isfinite(*points_per_unit_area)))
    throw Error(ErrorCode::InvalidArgument, "points per unit area " + shown(*points_per_unit_area) +
                                                ": the density asked for must be positive and finite");
  if (spacing && !(*spacing > 0 && std::isfinite(*spacing)))
    throw Error(ErrorCode::InvalidArgument,
                "spacing " + shown(*spacing) + ": the spacing asked for must be positive and finite");
  return {spacing, points_per_unit_area};
}

engine::OutputSampling output_sampling(const DecodingContext& context, const DensityRequest& request) {
  if (request.points_per_unit_area) return engine::OutputSampling::uniform(1 / std::sqrt(*request.points_per_unit_area));
  if (!request.spacing) return engine::OutputSampling::stored();
  const double unit = context.params.input_spacing;
  if (!(unit > 0)) return engine::OutputSampling::uniform(*request.spacing);
  return engine::OutputSampling::scaled(*request.spacing / unit);
}

engine::TileDecoder open_tile(const io::ContainerReader& reader, const DecodingContext& context,
                              std::size_t t, const engine::OutputSampling& sampling) {
  const std::string where = reader.name() + ": tile " + std::to_string(t);
  const std::vector<std::uint8_t> payload = reader.read_tile_payload(t);
  engine::TileDecoder decoder(context.params, context.dictionary, payload, where, sampling);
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
  if (decoder.direct_point_count() > 0) decoder.direct_points(parts.emplace_back(), parallel_pieces());
  return parts;
}

}  // namespace sspc::streaming
