#include "streaming/kept_tiles.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/kept_points.hpp"
#include "engine/coding/byte_stream.hpp"
#include "error/error.hpp"
#include "streaming/tile_attributes.hpp"

namespace sspc::streaming {

double coordinate_quantum(const io::SourceMetadata& metadata) {
  if (!metadata.las) return 0;
  const std::array<double, 3>& s = metadata.las->scale;
  const double q = std::min({s[0], s[1], s[2]});
  return std::isfinite(q) && q > 0 ? q : 0;
}

namespace {

bool cubic_grid(const io::SourceMetadata& metadata) {
  const std::array<double, 3>& s = metadata.las->scale;
  return s[0] == s[1] && s[1] == s[2];
}

// A cell narrower than every axis's step holds at most one grid value per
// axis, so rounding to the grid gives each coordinate back.
constexpr double kUnderQuantum = 1 - 1e-6;

}  // namespace

KeptLattice kept_lattice(std::optional<double> max_error, const io::SourceMetadata& metadata,
                         const std::array<double, 3>& bbox_min, const std::string& label) {
  KeptLattice l;
  l.quantum = coordinate_quantum(metadata);
  if (!max_error && l.quantum == 0)
    throw Error(ErrorCode::InvalidArgument,
                label + ": --keep-points needs --max-error: the input's coordinates have no declared step (a LAS "
                        "scale) to keep them within");
  l.max_error = max_error ? *max_error : l.quantum;
  if (!(std::isfinite(l.max_error) && l.max_error > 0))
    throw Error(ErrorCode::InvalidArgument, label + ": --max-error must be finite and positive");
  const double widest = engine::direct_step_for(l.max_error);
  if (l.quantum > 0 && l.quantum <= widest && cubic_grid(metadata)) {
    // Points on the input's grid lie at most (k - 1) / 2 steps of it from
    // the centre of a cell k steps wide, when k is odd.
    double k = std::floor(widest / l.quantum);
    if (std::fmod(k, 2.0) == 0) k -= 1;
    l.step = k * l.quantum;
    l.aligned = true;
    const std::array<double, 3>& offset = metadata.las->offset;
    for (int a = 0; a < 3; ++a)
      l.origin[a] = offset[a] + l.quantum * std::floor((bbox_min[a] - offset[a]) / l.quantum) - l.step / 2 - l.step;
  } else {
    // Near the quantum of a grid that is not cubic, stay under its step.
    l.step = l.quantum > 0 && widest < 2 * l.quantum ? std::min(widest, l.quantum * kUnderQuantum) : widest;
    for (int a = 0; a < 3; ++a) l.origin[a] = bbox_min[a] - l.step;
  }
  return l;
}

engine::CodecParameters kept_parameters(const KeptLattice& lattice) {
  engine::CodecParameters p;
  // No patches: what the parameters must still hold is set to the lattice.
  p.radius = lattice.step;
  p.seed_step = lattice.step;
  p.atoms = 1;
  p.sparsity = 1;
  p.target_error = lattice.max_error;
  p.coefficient_step = lattice.step;
  p.direct_error = lattice.max_error;
  p.direct_step = lattice.step;
  p.error_bound = true;
  p.tile_radius_scales = true;
  p.direct_sweeps = true;
  p.kept_points = true;
  engine::validate_parameters(p);
  return p;
}

engine::EncodedDictionary unused_dictionary(const engine::CodecParameters& params) {
  return engine::encode_dictionary(Eigen::MatrixXd::Zero(params.bins * params.bins, 1), params.bins,
                                   params.dictionary_bits, engine::dictionary_layout(params));
}

CloudFrame kept_frame(const KeptLattice& lattice, const std::array<double, 3>& bbox_min,
                      const std::array<double, 3>& bbox_max) {
  CloudFrame f;
  f.bbox_min = bbox_min;
  f.bbox_max = bbox_max;
  f.origin = lattice.origin;
  f.halo = 0;
  return f;
}

namespace {

// The order of a tile is chosen on its first points in input order (a
// stretch of the scan, or of the file's order, as the whole has); both
// orders on the whole took 2.5 times as long for the same choice on every
// shared scan.
constexpr std::size_t kTrialPoints = 32768;

TilePoints first_points(const TilePoints& tile, std::size_t count) {
  TilePoints t;
  t.tile = tile.tile;
  t.box = tile.box;
  t.own = std::min(tile.own, count);
  t.points.set_attribute_fields(tile.points.attributes.fields());
  for (std::size_t i = 0; i < t.own; ++i) t.points.append(tile.points, i);
  return t;
}

KeptTile code_in(engine::KeptOrder order, const TilePoints& tile, const engine::TileHeader& header,
                 const engine::CodecParameters& params, const std::vector<io::StoredAttribute>& attributes) {
  KeptTile out;
  out.header = header;
  const std::span<const double> own = std::span<const double>(tile.points.xyz).first(3 * tile.own);
  engine::KeptPoints kept = engine::encode_kept_points(params, out.header, own, order);
  engine::ByteWriter w;
  engine::write_tile_header(w, out.header, engine::TileHeaderLayout::WithRadiusScale);
  w.write_bytes(kept.streams);
  out.payload = w.take();
  out.points = kept.order.size();
  if (attributes.empty()) return out;
  // The decoder's positions, by the decoder's rule for a cell.
  const engine::DirectLattice lattice(out.header, params.direct_step);
  std::vector<double> decoded(3 * kept.order.size());
  for (std::size_t i = 0; i < kept.order.size(); ++i)
    lattice.position(lattice.cell_of(&own[3 * kept.order[i]]), &decoded[3 * i]);
  out.attribute_section = encode_kept_attributes(attributes, decoded, tile.points, kept.order,
                                                 order == engine::KeptOrder::Sequence);
  return out;
}

}  // namespace

KeptTile code_kept_tile(const TilePoints& tile, const CloudFrame& frame, const engine::CodecParameters& params,
                        const std::vector<io::StoredAttribute>& attributes) {
  // Regions reach a cell past the cloud's box on its outer sides; the
  // header's origin is a whole number of cells from the frame's.
  const engine::TileHeader header = tile_header_for(tile.box, frame, params.direct_step, params.direct_step);
  // Points as scanned (in time) or as placed (in space): whichever codes
  // the tile's first points smaller, attributes included. A tile of no more
  // points than the trial is coded both ways once, and keeps the smaller.
  const auto bytes = [](const KeptTile& t) { return t.payload.size() + t.attribute_section.size(); };
  const bool whole = tile.own <= kTrialPoints;
  const TilePoints trial = whole ? TilePoints{} : first_points(tile, kTrialPoints);
  const TilePoints& tried = whole ? tile : trial;
  KeptTile sequence = code_in(engine::KeptOrder::Sequence, tried, header, params, attributes);
  KeptTile lattice = code_in(engine::KeptOrder::Lattice, tried, header, params, attributes);
  const bool in_sequence = bytes(sequence) < bytes(lattice);
  if (whole) return in_sequence ? std::move(sequence) : std::move(lattice);
  return code_in(in_sequence ? engine::KeptOrder::Sequence : engine::KeptOrder::Lattice, tile, header, params,
                 attributes);
}

}  // namespace sspc::streaming
