#pragma once
// The tiles of a `--keep-points` container: every input point once, on one
// cubic lattice within the bound M, with its own attributes
// (engine/codec/kept_points.hpp). No patches, so no halo, no seeds and no
// dictionary to learn: the container's dictionary blob is one unused zero
// atom, which keeps the file a plain version 5 / 6 container.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "engine/codec/tile_header.hpp"
#include "io/attribute_blob.hpp"
#include "io/source_metadata.hpp"
#include "streaming/tile_encoding.hpp"

namespace sspc::streaming {

// The lattice every kept point goes on.
struct KeptLattice {
  double max_error = 0;  // M: no decoded point is farther from its input point
  double step = 0;       // the cell side, at most direct_step_for(M)
  // Cell centres are origin + (c + 1/2) step: on the input's own grid when
  // aligned, so a LAS output gives back the input's integers.
  std::array<double, 3> origin{};
  bool aligned = false;
  double quantum = 0;  // the input's coordinate step, 0 when it has none
};

// M is `max_error` when given, else the input's quantum q (the finest of
// a LAS file's scales): then every point decodes to its own coordinates.
// On a cubic grid (one scale), the step is the largest odd multiple k of q
// within direct_step_for(M), and the cells are placed so that their centres
// fall on the input's grid. Otherwise a plain lattice of direct_step_for(M),
// kept just under q when M is under 2 q (each cell then holds one grid value
// per axis, so rounding gives the coordinates back). InvalidArgument, naming `label`,
// when the input has no quantum and no M is given, or M is not finite and
// positive.
// The input's coordinate step: the finest of a LAS file's scales; 0 for a
// format that declares none.
double coordinate_quantum(const io::SourceMetadata& metadata);

KeptLattice kept_lattice(std::optional<double> max_error, const io::SourceMetadata& metadata,
                         const std::array<double, 3>& bbox_min, const std::string& label);

engine::CodecParameters kept_parameters(const KeptLattice& lattice);
// The one zero atom a kept container carries in place of a dictionary.
engine::EncodedDictionary unused_dictionary(const engine::CodecParameters& params);
CloudFrame kept_frame(const KeptLattice& lattice, const std::array<double, 3>& bbox_min,
                      const std::array<double, 3>& bbox_max);

struct KeptTile {
  engine::TileHeader header;
  std::vector<std::uint8_t> payload;
  std::vector<std::uint8_t> attribute_section;  // empty without attributes
  std::size_t points = 0;
};

// The tile's own points (its halo is not read), in lattice order or in
// their input order, whichever codes smaller; `attributes` as the container
// stores them (empty: none).
KeptTile code_kept_tile(const TilePoints& tile, const CloudFrame& frame, const engine::CodecParameters& params,
                        const std::vector<io::StoredAttribute>& attributes);

}  // namespace sspc::streaming
