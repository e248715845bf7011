#include "streaming/dictionary_pass.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "engine/codec/analytic_atoms.hpp"
#include "engine/codec/dictionary_size.hpp"
#include "engine/geometry/height_map_misfit.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "error/error.hpp"
#include "streaming/seed_chunks.hpp"

namespace sspc::streaming {

namespace {

// As many samples as a single index over the whole sample would get, spread
// over the tiles by their own points.
constexpr std::size_t kSpacingSamples = 4096;
// Points a training patch stands for in a sample tile's subset: about the
// own points per seed at the default radius, with room for empty patches.
constexpr std::size_t kSubsetPointsPerPatch = 128;
// The surface rule for R (--surface-radius): from the density's radius (bins^2 points per
// disc, enough for every bin) up the half octaves, while the median
// sampled disc's height map follows its points within the error asked
// for, the noise taken out (engine/geometry/height_map_misfit.hpp). Where
// a dense scan oversamples a smooth surface, the patches then follow the
// surface and the error, not the point count: at --error 0.00012 the
// merged bunny and its random half and quarter all take R = 6.5-6.7 mm
// and about 9.5 kB, at D2 0.179 mm against the 0.125 mm of the density's
// 3.3 mm on the full scan, which is why it is not the default
// (docs/results.md, "Patch radius by the surface").
// A bound (--max-error) under four times the error is the error asked for
// instead: the direct layer takes what the patches miss by more, so wider
// patches would only move points to it. Measured shares of the error on
// the tuning half: 0.9 and 1.0 grow the same clouds at the default.
constexpr int kMostSurfaceSteps = 4;
constexpr double kMisfitShareOfError = 1.0;
constexpr double kDirectPerError = 4;  // the default direct distance, in errors (codec_parameters.cpp)
constexpr double kMisfitQuantile = 0.5;
constexpr std::size_t kMisfitSamples = 512;

double median_coordinate(const TilePoints& t, int axis) {
  std::vector<double> v(t.own);
  for (std::size_t i = 0; i < t.own; ++i) v[i] = t.points.xyz[3 * i + axis];
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// A window of about `target` own points around the median of the tile's own
// points, with its own halo of width `halo` from the rest of the tile: the
// sample of a large tile costs as little as that, whatever the tile size.
TilePoints training_subset(const TilePoints& t, std::size_t target, double halo) {
  if (t.own <= target) return t;
  const double f = std::sqrt(static_cast<double>(target) / static_cast<double>(t.own));
  TilePoints sub;
  sub.tile = t.tile;
  double lo[2], hi[2];
  for (int a = 0; a < 2; ++a) {
    const double centre = median_coordinate(t, a);
    const double half = 0.5 * f * (t.box.max[a] - t.box.min[a]);
    lo[a] = centre - half;
    hi[a] = centre + half;
    sub.box.min[a] = lo[a];
    sub.box.max[a] = hi[a];
  }
  sub.box.min[2] = t.box.min[2];
  sub.box.max[2] = t.box.max[2];
  const auto within = [&](std::size_t i, double grow) {
    const double* p = &t.points.xyz[3 * i];
    return p[0] >= lo[0] - grow && p[0] <= hi[0] + grow && p[1] >= lo[1] - grow && p[1] <= hi[1] + grow;
  };
  for (std::size_t i = 0; i < t.own; ++i)
    if (within(i, 0)) sub.points.append(t.points, i);
  sub.own = sub.points.size();
  for (std::size_t i = 0; i < t.points.size(); ++i)
    if (!(i < t.own && within(i, 0)) && within(i, halo)) sub.points.append(t.points, i);
  return sub;
}

}  // namespace

std::vector<std::size_t> occupied_tiles(const TileBuckets& buckets) {
  std::vector<std::size_t> tiles;
  for (std::size_t t = 0; t < buckets.tile_count(); ++t)
    if (buckets.counts(t).own > 0) tiles.push_back(t);
  return tiles;
}

std::vector<std::size_t> sample_tiles(const TileBuckets& buckets, std::size_t max_tiles) {
  const std::vector<std::size_t> occupied = occupied_tiles(buckets);
  if (occupied.size() <= max_tiles) return occupied;
  std::vector<std::size_t> chosen;
  for (std::size_t k = 0; k < max_tiles; ++k)
    chosen.push_back(occupied[(2 * k + 1) * occupied.size() / (2 * max_tiles)]);
  return chosen;
}

namespace {

// Tile `tile` without its points.
TilePoints empty_tile(const TileBuckets& buckets, std::size_t tile) {
  TilePoints t;
  t.tile = tile;
  t.box = buckets.tile_box(tile);
  t.own = static_cast<std::size_t>(buckets.counts(tile).own);
  return t;
}

}  // namespace

TilePoints load_tile(const TileBuckets& buckets, std::size_t tile) {
  TilePoints t = empty_tile(buckets, tile);
  buckets.load(tile, t.points);
  return t;
}

TilePoints take_tile(TileBuckets& buckets, std::size_t tile) {
  TilePoints t = empty_tile(buckets, tile);
  buckets.hand_over(tile, t.points);
  return t;
}

DictionaryPass::DictionaryPass(TileBuckets& buckets, const CloudFrame& frame,
                               DictionaryPassOptions options)
    : buckets_(buckets), frame_(frame), options_(options),
      sample_(sample_tiles(buckets, options.max_tiles)) {
  // A single tile is the whole sample: prepared once, coded from the same
  // state. Otherwise each sampled tile lends a window of its points.
  const std::size_t window =
      sample_.empty() ? 0 : options_.training_patches * kSubsetPointsPerPatch / sample_.size();
  // The tiles' bucket files are read side by side.
  windows_.resize(sample_.size());
  tbb::parallel_for(std::size_t{0}, sample_.size(), [&](std::size_t k) {
    const std::size_t tile = sample_[k];
    // One tile is coded from the points its window holds.
    TilePoints points = buckets_.tile_count() > 1 ? training_subset(load_tile(buckets_, tile), window, buckets_.halo())
                                                  : take_tile(buckets_, tile);
    windows_[k] = std::make_unique<TileEncoding>(std::move(points), frame_);
  });
}

std::unique_ptr<TileEncoding> DictionaryPass::take(std::size_t tile) {
  if (buckets_.tile_count() != 1 || windows_.empty() || !windows_[0] || windows_[0]->points().tile != tile)
    return nullptr;
  return std::move(windows_[0]);
}

void DictionaryPass::hand_back() {
  if (buckets_.tile_count() != 1 || windows_.empty() || !windows_[0])
    throw Error(ErrorCode::Internal, "dictionary pass: no one-tile input to hand back");
  TilePoints points = std::move(*windows_[0]).release_points();
  windows_.clear();
  buckets_.hand_back(std::move(points.points));
}

engine::CodecParameters DictionaryPass::derive_parameters() {
  std::uint64_t own_total = 0;
  for (const auto& w : windows_) own_total += w->points().own;
  std::vector<engine::SpacingSamples> samples(windows_.size());
  tbb::parallel_for(std::size_t{0}, windows_.size(), [&](std::size_t k) {
    const std::uint64_t own = windows_[k]->points().own;
    if (own == 0) return;
    const auto count = static_cast<std::size_t>(std::max<std::uint64_t>(1, kSpacingSamples * own / own_total));
    samples[k] = windows_[k]->spacing_samples(count);
  });
  engine::SpacingSamples pooled;
  for (const engine::SpacingSamples& s : samples) pooled.append(s);
  // No points at all: the spacing of nothing, which only a given radius
  // turns into parameters (derive_parameters says so otherwise).
  const engine::SpacingEstimate estimate = pooled.estimate();
  engine::CodecOptions codec = options_.codec;
  // The halo was sized from pass 1's probe; a sample that asks for more
  // would see clipped neighbourhoods at tile borders.
  if (buckets_.tile_count() > 1) codec.largest_radius = buckets_.halo();
  engine::CodecParameters params = engine::derive_parameters(estimate, codec);
  // A tiled file's halo is sized from the density of its first points
  // (1.5 R): growing the container's R into it would leave its sparse
  // tiles no room for their own larger radius.
  if (!options_.surface_radius || codec.radius || buckets_.tile_count() > 1) return params;
  const int steps = surface_steps(params, estimate.plane_fit_residual);
  // Short of its most half octaves, a larger error may give the surface
  // rule more, from an error this sample does not say.
  if (steps < kMostSurfaceSteps) params.radius_growth.stop_known = false;
  if (steps == 0) return params;
  // The error stays the one the density's radius gave.
  codec.error = params.target_error;
  codec.radius = params.radius * std::exp2(0.5 * steps);
  engine::CodecParameters surface = engine::derive_parameters(estimate, codec);
  // The steps are on top of the error's growth, not instead of it.
  surface.radius_growth = params.radius_growth;
  return surface;
}

int DictionaryPass::surface_steps(const engine::CodecParameters& params, double noise) {
  std::uint64_t own_total = 0;
  for (const auto& w : windows_) own_total += w->points().own;
  const double budget = kMisfitShareOfError * std::min(params.target_error, params.direct_error / kDirectPerError);
  int steps = 0;
  for (int s = 1; s <= kMostSurfaceSteps; ++s) {
    const double radius = params.radius * std::exp2(0.5 * s);
    std::vector<std::vector<double>> parts(windows_.size());
    tbb::parallel_for(std::size_t{0}, windows_.size(), [&](std::size_t k) {
      const std::uint64_t own = windows_[k]->points().own;
      if (own == 0) return;
      const auto count = static_cast<std::size_t>(std::max<std::uint64_t>(1, kMisfitSamples * own / own_total));
      parts[k] = windows_[k]->height_map_misfits(radius, params.bins, noise, count);
    });
    std::vector<double> pooled;
    for (const auto& p : parts) pooled.insert(pooled.end(), p.begin(), p.end());
    if (engine::quantile_of(std::move(pooled), kMisfitQuantile) > budget) break;
    steps = s;
  }
  return steps;
}

engine::EncodedDictionary DictionaryPass::learn(const engine::CodecParameters& params, double& rms) {
  const std::size_t quota =
      sample_.empty() ? 0 : (options_.training_patches + sample_.size() - 1) / sample_.size();
  // Windows are prepared side by side, each with its own stages in
  // parallel too; their patches are joined in sample order.
  std::vector<Eigen::MatrixXd> parts(windows_.size());
  tbb::parallel_for(std::size_t{0}, windows_.size(), [&](std::size_t k) {
    windows_[k]->prepare(params);
    parts[k] = windows_[k]->training_signals(quota);
  });
  Eigen::Index columns = 0;
  std::uint64_t sample_seeds = 0, sample_own = 0;
  for (std::size_t k = 0; k < windows_.size(); ++k) {
    columns += parts[k].cols();
    sample_seeds += windows_[k]->seed_count();
    sample_own += windows_[k]->points().own;
  }
  // Windows are done with; a single tile stays for coding.
  if (buckets_.tile_count() > 1) windows_.clear();
  const engine::RadialGrid grid(params.bins, params.radius);
  Eigen::MatrixXd signals(grid.samples(), columns);
  Eigen::Index at = 0;
  for (const auto& p : parts) {
    signals.middleCols(at, p.cols()) = p;
    at += p.cols();
  }
  // The windows' seeds per own point, over the whole cloud.
  const double expected_patches = sample_own ? static_cast<double>(sample_seeds) *
                                                   static_cast<double>(buckets_.point_count()) /
                                                   static_cast<double>(sample_own)
                                             : 0;
  sample_seeds_ = sample_seeds;
  expected_patches_ = expected_patches;
  const int most_atoms = options_.codec.atoms ? params.atoms : engine::default_atom_count(expected_patches);
  // The analytic atoms come lowest degree first; a dictionary smaller than
  // their number starts from its share of them.
  const Eigen::MatrixXd analytic = engine::analytic_atoms(grid);
  // Too few patches to learn from: the analytic atoms alone.
  if (signals.cols() == 0)
    return engine::encode_dictionary(analytic.leftCols(std::min<Eigen::Index>(analytic.cols(), most_atoms)),
                                     params.bins, params.dictionary_bits, engine::dictionary_layout(params));
  // Unless given, the count is the file's choice up to the default's where
  // R grows with the error (past twice the noise) and the default is its
  // least: there the patches fall with the error and the dictionary is a
  // fixed cost. At the density's R the patches are as many as it gives,
  // and where the default is larger they are many: the training error
  // misjudges there what fewer atoms cost the direct layer and D2 (the
  // generated city of bench/clouds-split.txt took 8 atoms at its default,
  // for 1.6 % more bytes and 0.37 dB less; a generated 5 M city at 16 times
  // its noise 12 of its 22, for 3.8 % more bytes and 0.13 dB more). A given
  // sparsity is never cut by a smaller dictionary.
  const bool chosen = !options_.codec.atoms && params.radius_growth.factor > 1 && most_atoms <= engine::kDefaultAtoms;
  const std::vector<int> counts =
      chosen ? engine::atom_count_candidates(most_atoms, options_.codec.sparsity.value_or(1))
             : std::vector<int>{most_atoms};
  // The sparse coding of the training patches, piece by piece, on the
  // arena's threads.
  engine::SizedDictionary sized = engine::learn_sized_dictionary(
      {.signals = signals,
       .analytic = analytic,
       .bins = params.bins,
       .patches = std::max(expected_patches, static_cast<double>(signals.cols())),
       .coefficient_step = params.coefficient_step,
       .dead_zone = params.dead_zone,
       .omp_error = params.omp_error,
       .target_error = params.target_error,
       .sparsity = params.sparsity,
       .dictionary_bits = options_.codec.dictionary_bits,
       .iterations = options_.iterations,
       .grow = options_.grow,
       .radius_growth = params.radius_growth.factor,
       .layout = engine::dictionary_layout(params)},
      counts, parallel_pieces());
  rms = sized.rms;
  return std::move(sized.stored);
}

}  // namespace sspc::streaming
