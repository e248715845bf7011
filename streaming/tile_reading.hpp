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

// The file's codec parameters; the parser's error (Corrupted, or
// VersionUnsupported for a later blob) naming the file.
engine::CodecParameters file_parameters(const io::ContainerReader& reader);

// Throws Corrupted (or the parser's code) naming the file when the
// parameters or the dictionary are unusable or disagree on the atom count.
DecodingContext decoding_context(const io::ContainerReader& reader);

// A density other than the stored one, asked for in one of two ways (at
// most one; docs/library.md, "Decoding at another density"):
// - spacing: the density the input would have at a median nearest-neighbour
//   spacing of `spacing`, in the measure of the input's own, which the file
//   stores: every region is thinned (or thickened) by the same factor, so
//   twice the input's spacing keeps a quarter of the points;
// - points_per_unit_area: one square lattice everywhere, of step 1/sqrt(D).
struct DensityRequest {
  std::optional<double> spacing;
  std::optional<double> points_per_unit_area;
  bool given() const { return spacing || points_per_unit_area; }
};

// The request checked: InvalidArgument when both are given or the one given
// is not positive and finite.
DensityRequest checked_density(std::optional<double> spacing, std::optional<double> points_per_unit_area);

// How the tiles of this file are sampled for `request`. A file that does
// not store its input's spacing (before parameters "SPP6", and kept points)
// takes a spacing as one lattice step everywhere, as a density is taken.
engine::OutputSampling output_sampling(const DecodingContext& context, const DensityRequest& request);

// Tile t with its checksum, frame, streams and region checked (the region
// in the tile must equal the index's). The decoder refers to `context`;
// sampling: the density asked for (TileDecoder).
engine::TileDecoder open_tile(const io::ContainerReader& reader, const DecodingContext& context,
                              std::size_t t,
                              const engine::OutputSampling& sampling = engine::OutputSampling::stored());

// The points of a tile, in the decoder's order: one part per fixed seed
// chunk (so the order does not depend on threads), then the direct points.
// The one way a tile's points are made, for the decompressor and for the
// encoder, which gives attributes to exactly these points.
std::vector<std::vector<double>> decode_tile_points(engine::TileDecoder& decoder);

}  // namespace sspc::streaming
