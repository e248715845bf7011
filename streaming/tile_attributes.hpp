#pragma once
// A tile's attributes, between io/'s columns and the engine's coders. The
// decoder resamples the surface, so attributes live on the decoded points:
// the encoder decodes its own payload (decode_tile_points, the decoder's
// one way), gives each decoded point values from the tile's input points
// (own and halo) and codes one stream per attribute in the order of those
// points; the decoder rebuilds the same order from the same points.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/attribute_blob.hpp"
#include "io/point_block.hpp"

namespace sspc::streaming {

// The finest step a continuous attribute is coded within by default (each
// tile coarsens it by powers of two while the quantization noise stays
// within an eighth of its resampling's own error), from the largest
// magnitude it takes in the input (`peak`): 1 for integer fields, a
// 65536th of the power of two at or above the peak for floats, 1e-6 s for
// GPS time.
double default_attribute_step(const io::AttributeField& field, double peak);

// The finest step of a continuous attribute of kept points: 1 for integer
// fields (exact), 2^-61 of the power of two at or above the peak for floats,
// which each tile coarsens to the largest step every one of its values is a
// whole multiple of (exact, but for values under 2^-8 of the peak).
double exact_attribute_step(const io::AttributeField& field, double peak);

// What the container stores of each attribute. steps: the user's, by
// canonical name ("rgb" for red, green and blue), overriding the default;
// InvalidArgument for a name that is not a continuous attribute of the
// input or a step that is not finite and positive. kept: the steps of kept
// points (exact_attribute_step) rather than resampled ones.
std::vector<io::StoredAttribute> plan_attributes(const std::vector<io::AttributeField>& fields,
                                                 const std::vector<double>& peaks,
                                                 const std::map<std::string, double>& steps, bool kept = false);

// The attribute section of a tile whose decoded points are `decoded_xyz`
// (3 D doubles, the decoder's order) from the first `own` points of
// `input` (with the attributes of `stored`, in that order): the tile's own
// points. Its halo's points lie beyond the decoded points, so the nearest
// decoded point of each would be one at the border, and their values would
// pull the border's away from its own input's.
std::vector<std::uint8_t> encode_tile_attributes(const std::vector<io::StoredAttribute>& stored,
                                                 std::span<const double> decoded_xyz, const io::PointBlock& input,
                                                 std::size_t own);

// The section encode_tile_attributes makes when each attribute holds one
// value over the first `own` points of `input` (as LAS files often do:
// flags, point source, a format's fields the scanner leaves at zero), made
// without the decoded points or a coding order; none when an attribute
// varies. Only for a tile that decodes to at least one point: a tile of none
// has empty streams.
std::optional<std::vector<std::uint8_t>> encode_uniform_tile_attributes(const std::vector<io::StoredAttribute>& stored,
                                                                        const io::PointBlock& input, std::size_t own);

// The attribute section of a tile of kept points (engine/codec/
// kept_points.hpp): decoded point i, at decoded_xyz[3 i], is input point
// order[i] of the tile's own, and carries its values, within the steps of
// `stored` (exact by default). in_sequence: the points decode in their input
// order, and each stream is coded in that order or the spatial one,
// whichever is smaller, after a byte saying which (0 spatial, 1 sequence).
std::vector<std::uint8_t> encode_kept_attributes(const std::vector<io::StoredAttribute>& stored,
                                                 std::span<const double> decoded_xyz, const io::PointBlock& input,
                                                 std::span<const std::uint32_t> order, bool in_sequence);

// Decodes the attributes `wanted` (indices into `stored`, ascending) of a
// tile's section into `out`, whose fields must be theirs, as D rows;
// in_sequence for a tile of kept points in input order (their streams
// begin with an order byte).
// Throws VersionUnsupported for a coder this build does not know,
// Corrupted / Truncated naming `context` for a bad section or stream.
void decode_tile_attributes(const std::vector<io::StoredAttribute>& stored, const std::vector<std::size_t>& wanted,
                            std::span<const std::uint8_t> section, std::span<const double> decoded_xyz,
                            io::AttributeTable& out, const std::string& context, bool in_sequence = false);

}  // namespace sspc::streaming
