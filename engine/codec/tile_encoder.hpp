#pragma once
// Compresses one tile to bytes. The stages are separate calls so that the
// caller (streaming/) can run the per-seed ones in parallel over disjoint
// seed ranges; the engine itself starts no threads. Order:
//   select_seeds → build_patches(ranges) → [dictionary learned by the caller
//   from training_signals(ranges)] → code_patches(ranges) → start_reconstruction →
//   rebuild_patches(ranges) → prepare_sampling → sample_surface and
//   judge_patch(ranges) → [refused_competitors, prepare_sampling,
//   resample_surface of those changed] → set_surface → find_nearest_surface(ranges of
//   own points) → balance_density → [prepare_sampling, sample_surface of the
//   moved, set_surface] → find_direct_points(ranges of own points) → finish.
//   tile_coding_stages.hpp runs them in this order.
// The reconstruction is the decoder's own (PatchReconstruction), so the
// points it misses are exactly those the decoder would miss.
#include <array>
#include <limits>
#include <memory>
#include <memory_resource>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/patch_extractor.hpp"
#include "engine/codec/patch_reconstruction.hpp"
#include "engine/codec/seed_record.hpp"
#include "engine/codec/tile_header.hpp"
#include "engine/codec/tile_streams.hpp"
#include "engine/dictionary/batch_omp.hpp"
#include "engine/geometry/point_hash_grid.hpp"
#include "engine/geometry/radius_index.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

struct TileInput {
  // The tile's own points first, then its halo (3*N doubles), and the grid
  // over them that answers the patch-radius queries; both must outlive the
  // encoder.
  std::span<const double> xyz;
  const PointHashGrid& grid;
  std::span<const float> normals;  // empty or 3*N
  TileHeader header;               // seed cell origin and the region the tile owns
  // Points [0, own_points) may become seeds and must be covered; the rest
  // only lends patches near the border their whole neighbourhood.
  std::size_t own_points = std::numeric_limits<std::size_t>::max();
  // Where the encoder's large arrays (its point indexes) come from; it must
  // outlive the encoder.
  std::pmr::memory_resource* memory = std::pmr::get_default_resource();
  // Empty, or per point its place in the input: the direct cells are then
  // tried in that order too (direct form 5).
  std::span<const std::uint32_t> input_order = {};
};

class TileEncoder {
 public:
  TileEncoder(const CodecParameters& params, const TileInput& input);

  std::size_t select_seeds();
  std::size_t seed_count() const { return cells_.size(); }
  std::size_t uncovered_points() const { return extractor_.uncovered_points(); }

  void build_patches(std::size_t begin, std::size_t end);
  // Weighted height maps (k by n) of up to max_count patches spread evenly
  // over the seed order, for learning the dictionary, in two steps so the
  // columns can be filled over ranges (training_signals in
  // tile_coding_stages.hpp): the patches chosen, then columns [begin, end)
  // of y (k by chosen.size()).
  std::vector<std::size_t> training_patches(std::size_t max_count) const;
  Eigen::Index signal_length() const;  // k, the rows of y
  void fill_training_signals(std::span<const std::size_t> chosen, std::size_t begin, std::size_t end,
                             Eigen::MatrixXd& y) const;
  // omp: over the decoded dictionary.
  void code_patches(const BatchOmp& omp, std::size_t begin, std::size_t end);

  // dictionary: the decoded one, which must outlive the encoder.
  void start_reconstruction(const Eigen::MatrixXd& dictionary, const PieceRunner& run = {});
  void rebuild_patches(std::size_t begin, std::size_t end);
  void prepare_sampling();
  // Appends the decoder's points of seed i; with lattice_index, the
  // lattice point of each too (for resample_surface).
  void sample_surface(std::size_t i, std::vector<double>& xyz,
                      std::vector<std::uint32_t>* lattice_index = nullptr) const;
  // Refuses patch i when most of its points (as sampled) are far from every
  // input point: a surface where the input has none (two layers averaged,
  // vegetation, a thin part's rim). A refused patch is left out of the
  // payload; sample again after prepare_sampling() when any was refused.
  void judge_patch(std::size_t i, std::span<const double> points);
  bool any_refused() const;
  // Per seed, the refused patches it competed with; its points change
  // with the refusals (`changed`) when it has any or was refused. Before
  // the next prepare_sampling().
  SilencedCompetitors refused_competitors() const;
  // After that prepare_sampling(): seed i's points with the refusals, from
  // those sample_surface(i, .., lattice_index) gave before them, sampled
  // again only near the refused (PatchReconstruction::resample).
  void resample_surface(std::size_t i, const SilencedCompetitors& refused, const SurfaceSampler::EarlierPoints& earlier,
                        std::vector<double>& xyz) const;
  // Every seed's points, in seed order, in parts read only here.
  void set_surface(std::span<const std::span<const double>> parts, const PieceRunner& run = {});
  std::size_t own_point_count() const { return own_points_; }
  // Notes, for own points [begin, end) of the tile's cell order (which
  // visits every own point once), the surface point nearest each within
  // the direct error: the patch whose point it is stands for it. After
  // set_surface.
  void find_nearest_surface(std::size_t begin, std::size_t end);
  // Moves each patch's density level so that it emits about the points it
  // stands for (density_balance.hpp); seed_ends[i]: one past the last
  // surface point of seed i. Returns, per seed, 1 when its level moved:
  // sample those again after prepare_sampling(), then set_surface.
  std::vector<std::uint8_t> balance_density(std::span<const std::size_t> seed_ends);
  // Flags own points [begin, end) of the tile's cell order farther than
  // the direct error from the surface; unless the error is a bound, not the outliers among them
  // (tile_encoder.cpp says how they are told apart).
  void find_direct_points(std::size_t begin, std::size_t end);

  // The payload: tile header, then the streams, which `run` codes at once
  // or in turn. keep_direct: the decoded direct points too, where they need
  // no decode (EncodedTile::direct).
  EncodedTile finish(const PieceRunner& run = {}, bool keep_direct = false);

  // Heights of patch i in the weighted domain (what the dictionary codes).
  // Into y, which a caller reuses from patch to patch.
  void weighted_heights(std::size_t i, Eigen::VectorXd& y) const;

 private:
  // The lattice cell of each point coded directly, in point order.
  std::vector<DirectCell> direct_point_cells() const;
  // Those cells in canonical order, once each (none for a scatter too wide
  // to be anything but outliers).
  std::vector<DirectCell> direct_cells(std::vector<DirectCell> point_cells) const;
  // The canonical cells in the input's order, each where its first input
  // point lies; empty without the input's order (finish() decides where it
  // is tried).
  std::vector<DirectCell> direct_cells_in_input_order(const std::vector<DirectCell>& point_cells,
                                                      const std::vector<DirectCell>& canonical) const;
  // The points coded directly, in point order, for a sensor-sweep trial.
  std::vector<double> direct_positions() const;
  // How many of the points no seed covers would lie within R of a point,
  // were they spread evenly over the tile's box.
  double uncovered_points_nearby() const;

  const CodecParameters& params_;
  TileHeader header_;
  std::size_t own_points_;
  std::pmr::memory_resource* memory_;
  std::span<const std::uint32_t> input_order_;  // per point, or empty
  PatchExtractor extractor_;
  std::vector<SeedCell> cells_;
  std::vector<SeedPatch> patches_;
  std::vector<SeedRecord> records_;
  std::unique_ptr<PatchReconstruction> reconstruction_;
  // All the tile's points while patches are judged, then the surface,
  // each for queries of the direct error.
  std::unique_ptr<RadiusIndex> input_index_;
  std::unique_ptr<RadiusIndex> surface_index_;
  bool keep_every_miss_ = false;  // outliers too sparse to matter
  // Per sampled own point (SampledError), its distance to the surface, or
  // +inf beyond the sample's reach; written by find_direct_points.
  std::vector<double> sampled_distance_;
  // What finish() reports of them, the direct points taken into account.
  SampledError sampled_error(bool direct_kept) const;
  std::vector<std::uint8_t> direct_;   // per own point
  std::vector<std::uint8_t> refused_;  // per seed
  std::vector<std::uint32_t> nearest_surface_;  // per own point, while densities are balanced
  // The own points in the order of the tile's grid cells: the surface
  // queries walk them so, each answer being the point's alone, for the
  // cache (the input's own order may scatter them over the tile).
  std::vector<std::uint32_t> own_in_cell_order_;
  // Per own point, 1 when that nearest surface point lies within the
  // direct error by a margin (find_nearest_surface), then (balance_density)
  // when it is also of a seed whose level stayed: the point stays covered,
  // and find_direct_points need not ask the final surface.
  std::vector<std::uint8_t> well_covered_;
  std::vector<std::uint8_t> stays_covered_;
};

// Output lattice spacing level of a patch with `inliers` points over its
// support (tangent-plane area), so decoded density follows the input's: the
// first guess, which balance_density corrects where patches overlap.
bool density_level(const PatchSamples& samples, double radius, std::int32_t& level);

}  // namespace sspc::engine
