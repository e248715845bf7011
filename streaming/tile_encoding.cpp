#include "streaming/tile_encoding.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/codec/tile_coding_stages.hpp"
#include "engine/geometry/canonical_order.hpp"
#include "engine/geometry/height_map_misfit.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "engine/geometry/surface_bending.hpp"
#include "error/error.hpp"
#include "streaming/seed_chunks.hpp"

namespace sspc::streaming {

engine::TileHeader tile_header_for(const TileBox& box, const CloudFrame& frame, double seed_step,
                                   double margin) {
  engine::TileHeader h;
  for (int a = 0; a < 3; ++a) {
    const bool splits = a < 2;  // the layout cuts x and y, never z
    h.region_min[a] = splits && box.min[a] > frame.bbox_min[a] ? box.min[a] : frame.bbox_min[a] - margin;
    h.region_max[a] = splits && box.max[a] < frame.bbox_max[a] ? box.max[a] : frame.bbox_max[a] + margin;
    // Seed cells count from a lattice point at or below the region, so the
    // tile's seeds sit where an untiled coding would put them.
    h.origin[a] = frame.origin[a] + seed_step * std::floor((h.region_min[a] - frame.origin[a]) / seed_step);
  }
  return h;
}

namespace {

// A grid answers every query exactly whatever its cells; they only set
// the cost. Patch neighbourhoods (radius R) are cheapest over cells of
// about R, which read 3 x 3 x 3 of them; anything from R/2 to 2 R costs
// about as much.
constexpr double kWidestCellPerRadius = 2;
constexpr double kNarrowestCellPerRadius = 0.5;
// Before R is known: cells the halo wide (1.5 R from the file's first
// points), or for a single tile, which has no halo, cells as wide as the
// default R would be if the points covered half their box's surface, at
// bins^2 = 256 points per R-disc: about 80 points per cell.
constexpr double kPointsPerCell = 80;
// Enough for a tile's own density, as the sample tiles together give the
// container's.
constexpr std::size_t kTileSpacingSamples = 4096;
// A tile is flat enough for patches a half octave wider when three
// quarters of its discs of that radius bend by at most 0.1
// (engine/geometry/surface_bending.hpp), as a sphere of twice R bends
// over the grown radius; the last quarter is left to edges, poles and
// vegetation. Measured on the shared scans cut into 10 to 16 tiles and on
// the city (docs/results.md, "Patches that grow where the surface is
// flat"): the BD-rate falls or stays even on every one; the median at 0.05
// or the quartile at 0.12 let rough airborne tiles grow, and those lose.
constexpr double kFlatQuantile = 0.75;
constexpr double kFlatBending = 0.1;
constexpr std::size_t kTileBendingSamples = 512;

double cell_before_radius(const TilePoints& t, double halo) {
  if (halo > 0) return halo;
  const std::size_t n = t.points.size();
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      const double v = t.points.xyz[3 * i + a];
      lo[a] = i == 0 ? v : std::min(lo[a], v);
      hi[a] = i == 0 ? v : std::max(hi[a], v);
    }
  const double e[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  const double area = e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
  const double cell = std::sqrt(kPointsPerCell * area / static_cast<double>(std::max<std::size_t>(n, 1)));
  if (cell > 0 && std::isfinite(cell)) return cell;
  return std::max({e[0], e[1], e[2], 1.0});  // a line, a point or nothing: one cell will do
}

// Points at one position in the order of their normals, then of their
// attributes: copies that differ in neither are the same point twice.
engine::CopyOrder copy_order(const io::PointBlock& b) {
  return [&b](std::uint32_t p, std::uint32_t q) {
    if (b.has_normals())
      for (std::size_t c = 0; c < 3; ++c)
        if (b.normals[3 * std::size_t{p} + c] != b.normals[3 * std::size_t{q} + c])
          return b.normals[3 * std::size_t{p} + c] < b.normals[3 * std::size_t{q} + c];
    return b.attributes.has_fields() && b.attributes.values_before(p, q);
  };
}

}  // namespace

TileEncoding::TileEncoding(TilePoints points, const CloudFrame& frame, std::pmr::memory_resource* memory)
    : points_(std::move(points)),
      given_order_(engine::canonical_order(points_.points.xyz, points_.own, copy_order(points_.points))),
      frame_(frame),
      memory_(memory) {
  points_.points.reorder(given_order_);
}

TilePoints TileEncoding::release_points() && {
  std::vector<std::uint32_t> back(given_order_.size());
  for (std::size_t k = 0; k < back.size(); ++k) back[given_order_[k]] = static_cast<std::uint32_t>(k);
  points_.points.reorder(back);
  return std::move(points_);
}

const engine::PointHashGrid& TileEncoding::grid_near(double cell) {
  const bool fits = grid_ && grid_->cell_side() >= kNarrowestCellPerRadius * cell &&
                    grid_->cell_side() <= kWidestCellPerRadius * cell;
  // The grid's radius is half its cell.
  if (!fits)
    grid_ = std::make_unique<engine::PointHashGrid>(points_.points.xyz, cell / 2, parallel_pieces(), memory_);
  return *grid_;
}

engine::SpacingSamples TileEncoding::spacing_samples(std::size_t count) {
  const engine::PointHashGrid& grid = grid_ ? *grid_ : grid_near(cell_before_radius(points_, frame_.halo));
  return engine::sample_spacing(points_.points.xyz, grid, count, points_.own, parallel_pieces());
}

std::vector<double> TileEncoding::height_map_misfits(double radius, int bins, double noise, std::size_t count) {
  return engine::height_map_misfits(points_.points.xyz, grid_near(radius), radius, bins, noise, count, points_.own,
                                    parallel_pieces());
}

int TileEncoding::radius_scale(const engine::CodecParameters& params, double growth, bool grow_where_flat) {
  if (points_.own == 0) return 0;
  const engine::SpacingEstimate spacing = spacing_samples(kTileSpacingSamples).estimate();
  const double wanted = spacing.radius_holding(static_cast<double>(params.bins) * params.bins) * growth;
  const int s = engine::radius_scale_for(params, wanted, frame_.halo);
  if (!grow_where_flat || s == engine::kMaxRadiusScale) return s;
  const double grown = engine::tile_parameters(params, s + 1).radius;
  if (grown > frame_.halo) return s;
  const double bending =
      engine::bending_quantile(points_.points.xyz, grid_near(grown), grown, spacing.plane_fit_residual,
                               kFlatQuantile, kTileBendingSamples, points_.own, parallel_pieces());
  return bending <= kFlatBending ? s + 1 : s;
}

void TileEncoding::prepare(const engine::CodecParameters& params, int radius_scale) {
  params_ = engine::tile_parameters(params, radius_scale);
  header_ = tile_header_for(points_.box, frame_, params_.seed_step, params_.radius);
  header_.radius_scale = radius_scale;
  const engine::PointHashGrid& grid = grid_near(params_.radius);
  encoder_ = std::make_unique<engine::TileEncoder>(
      params_, engine::TileInput{points_.points.xyz, grid, points_.points.normals, header_, points_.own, memory_,
                                 given_order_});
  const std::size_t seeds = encoder_->select_seeds();
  for_seed_chunks(seeds, [&](std::size_t, std::size_t b, std::size_t e) { encoder_->build_patches(b, e); });
}

Eigen::MatrixXd TileEncoding::training_signals(std::size_t count) const {
  return engine::training_signals(*encoder_, count, SeedChunkRanges{});
}

engine::EncodedTile TileEncoding::code(const engine::BatchOmp& omp, const engine::CodecParameters& container,
                                       bool keep_surface) {
  // The encoder reads these through its reference to params_.
  params_.atoms = container.atoms;
  params_.sparsity = container.sparsity;
  if (omp.atom_count() != params_.atoms)
    throw Error(ErrorCode::Internal, "tile encoder: the dictionary holds " + std::to_string(omp.atom_count()) +
                                         " atoms, the parameters say " + std::to_string(params_.atoms));
  return engine::code_tile(*encoder_, omp, SeedChunkRanges{}, keep_surface);
}

}  // namespace sspc::streaming
