#include "engine/codec/tile_decoder.hpp"

#include <cmath>

#include "engine/codec/direct_fill.hpp"
#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/lattice_thinning.hpp"
#include "error/error.hpp"

namespace sspc::engine {

namespace {

constexpr double kMaxTilePoints = 4294967296.0;  // the container's per-tile limit

CodecParameters parameters_of(const CodecParameters& params, const TileHeader& header, const std::string& context) {
  try {
    return tile_parameters(params, header.radius_scale);
  } catch (const Error& e) {
    throw Error(ErrorCode::Corrupted, context + ": tile header: radius scale " +
                                          std::to_string(header.radius_scale) + ": " + e.what());
  }
}

// What bounds the points seed r's lattice can emit: at its own spacing
// R · 2^(ℓ/8), 4 (R / spacing)² + 4 (docs/format.md); at a requested one,
// whose lattice is shifted off the seed, (2 R / spacing + 2)², the square
// around the disc.
double lattice_bound(const SeedRecord& r, double radius, const OutputSampling& sampling) {
  if (sampling.is_stored()) return 4 * std::exp2(-2.0 * r.density_level / kDensitySteps) + 4;
  const double across = 2 * radius / lattice_step(r, radius, sampling) + 2;
  return across * across;
}

TileContent content_of(const CodecParameters& params, const Eigen::MatrixXd& dictionary,
                       std::span<const std::uint8_t> payload, const TileHeader& header,
                       const std::string& context, const OutputSampling& sampling) {
  if (dictionary.rows() != params.bins * params.bins || dictionary.cols() != params.atoms)
    throw Error(ErrorCode::Corrupted, context + ": dictionary does not match the parameters");
  TileContent content =
      decode_tile_streams(tile_streams_part(payload, tile_header_layout(params), context), params, context);
  // Direct points come from the tile's own input points, which lie in its
  // region: a region empty on an axis can hold none.
  const std::size_t direct = content.direct_count();
  for (int a = 0; a < 3 && direct > 0; ++a)
    if (!(header.region_min[a] < header.region_max[a]))
      throw Error(ErrorCode::Corrupted, context + ": " + std::to_string(direct) +
                                            " direct points in a region empty along " + std::string(1, "xyz"[a]));
  // The lattice bounds what a patch can emit: refuse before sampling a
  // payload that would exceed what a tile may hold.
  double bound = static_cast<double>(direct + content.direct_filled);
  for (const SeedRecord& r : content.records)
    if (!r.empty) bound += lattice_bound(r, params.radius, sampling);
  if (bound > kMaxTilePoints)
    throw Error(ErrorCode::LimitExceeded, context + ": densities ask for up to " +
                                              std::to_string(static_cast<std::uint64_t>(bound)) +
                                              " points, over the limit of a tile");
  return content;
}

}  // namespace

TileDecoder::TileDecoder(const CodecParameters& params, const Eigen::MatrixXd& dictionary,
                         std::span<const std::uint8_t> payload, std::string context,
                         const OutputSampling& sampling)
    : header_(read_tile_header(payload, tile_header_layout(params), context)),
      params_(parameters_of(params, header_, context)),
      sampling_(sampling),
      content_(content_of(params_, dictionary, payload, header_, context, sampling)),
      surface_(params_, dictionary, header_, content_.records, sampling) {}

namespace {

// The coded direct points: the cells' positions, then the given points.
void coded_direct_points(const TileHeader& header, double direct_step, std::span<const DirectCell> cells,
                         std::span<const double> direct_xyz, std::vector<double>& xyz) {
  const DirectLattice lattice(header, direct_step);
  for (const DirectCell& c : cells) {
    double p[3];
    lattice.position(c, p);
    xyz.insert(xyz.end(), {p[0], p[1], p[2]});
  }
  for (std::size_t i = 0; i < direct_xyz.size(); i += 3) {
    double p[3];
    clamp_to_region(header, &direct_xyz[i], p);
    xyz.insert(xyz.end(), {p[0], p[1], p[2]});
  }
}

// Then the filled ones beside those from xyz[first].
void filled_direct_points(const TileHeader& header, double direct_step, std::size_t first, std::size_t filled,
                          std::vector<double>& xyz, const PieceRunner& run) {
  if (filled == 0) return;
  const std::vector<double> coded_xyz(xyz.begin() + static_cast<std::ptrdiff_t>(first), xyz.end());
  fill_direct_points(coded_xyz, filled, direct_step, header, xyz, run);
}

}  // namespace

void stored_direct_points(const TileHeader& header, double direct_step, std::span<const DirectCell> cells,
                          std::span<const double> direct_xyz, std::size_t filled, std::vector<double>& xyz,
                          const PieceRunner& run) {
  const std::size_t first = xyz.size();
  coded_direct_points(header, direct_step, cells, direct_xyz, xyz);
  filled_direct_points(header, direct_step, first, filled, xyz, run);
}

void TileDecoder::direct_points(std::vector<double>& xyz, const PieceRunner& run) const {
  const std::size_t first = xyz.size();
  coded_direct_points(header_, params_.direct_step, content_.direct, content_.direct_xyz, xyz);
  // The filled points lie within a step of a coded one, so a coarser
  // output would drop nearly all of them again: they are only made at the
  // stored density or a finer one, and a scaled thinning keeps as many more
  // coded points as they would have been.
  const std::size_t coded = xyz.size() / 3 - first / 3;
  const bool coarser = (sampling_.kind == OutputSampling::Kind::Uniform && sampling_.value >= params_.direct_step) ||
                       (sampling_.kind == OutputSampling::Kind::Scaled && sampling_.value > 1);
  if (!coarser) filled_direct_points(header_, params_.direct_step, first, content_.direct_filled, xyz, run);
  if (sampling_.kind == OutputSampling::Kind::Uniform) thin_on_lattice(xyz, first / 3, sampling_.value);
  if (sampling_.kind == OutputSampling::Kind::Scaled && coarser && coded > 0) {
    const double stood_for = static_cast<double>(coded + content_.direct_filled) / static_cast<double>(coded);
    thin_in_order(xyz, first / 3, stood_for / (sampling_.value * sampling_.value));
  }
}

}  // namespace sspc::engine
