#pragma once
// Reading tiles back from a container, shared by decompression and
// verification: the parameters and atoms every tile needs, read once, and
// one tile read, checked and parsed.
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/tile_decoder.hpp"
#include "io/container_reader.hpp"

namespace sspc::streaming {

struct DecodingContext {
  engine::CodecParameters params;
  Eigen::MatrixXd dictionary;
};

// Throws Corrupted (or the parser's code) naming the file when the
// parameters or the dictionary are unusable or disagree on the atom count.
DecodingContext decoding_context(const io::ContainerReader& reader);

// Tile t with its checksum, frame, streams and region checked (the region
// in the tile must equal the index's). The decoder refers to `context`;
// spacing: the step between decoded points asked for (TileDecoder), unset
// for the stored density.
engine::TileDecoder open_tile(const io::ContainerReader& reader, const DecodingContext& context,
                              std::size_t t, std::optional<double> spacing = std::nullopt);

// The points of a tile, in the decoder's order: one part per fixed seed
// chunk (so the order does not depend on threads), then the direct points.
// The one way a tile's points are made, for the decompressor and for the
// encoder, which gives attributes to exactly these points.
std::vector<std::vector<double>> decode_tile_points(engine::TileDecoder& decoder);

}  // namespace sspc::streaming
