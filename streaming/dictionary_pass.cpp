#include "streaming/dictionary_pass.hpp"

#include <algorithm>

#include "engine/codec/analytic_atoms.hpp"
#include "engine/dictionary/ksvd.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "error/error.hpp"

namespace sspc::streaming {

namespace {

// As many samples as a single tree over the whole sample would get, spread
// over the tiles by their own points.
constexpr std::size_t kSpacingSamples = 4096;

}  // namespace

std::vector<std::size_t> sample_tiles(const TileBuckets& buckets, std::size_t max_tiles) {
  std::vector<std::size_t> occupied;
  for (std::size_t t = 0; t < buckets.tile_count(); ++t)
    if (buckets.counts(t).own > 0) occupied.push_back(t);
  if (occupied.size() <= max_tiles) return occupied;
  std::vector<std::size_t> chosen;
  for (std::size_t k = 0; k < max_tiles; ++k)
    chosen.push_back(occupied[(2 * k + 1) * occupied.size() / (2 * max_tiles)]);
  return chosen;
}

TilePoints load_tile(const TileBuckets& buckets, std::size_t tile) {
  TilePoints t;
  t.tile = tile;
  t.box = buckets.tile_box(tile);
  buckets.load(tile, t.points);
  t.own = static_cast<std::size_t>(buckets.counts(tile).own);
  return t;
}

DictionaryPass::DictionaryPass(const TileBuckets& buckets, const CloudFrame& frame,
                               DictionaryPassOptions options)
    : buckets_(buckets), frame_(frame), options_(options),
      sample_(sample_tiles(buckets, options.max_tiles)) {}

std::unique_ptr<TileEncoding> DictionaryPass::open(std::size_t tile) {
  if (auto kept = take(tile)) return kept;
  return std::make_unique<TileEncoding>(load_tile(buckets_, tile), frame_);
}

void DictionaryPass::keep_or_drop(std::unique_ptr<TileEncoding> t) {
  const std::uint64_t n = t->points().points.size();
  if (kept_points_ + n > options_.cached_points) return;
  kept_points_ += n;
  kept_.emplace(t->points().tile, std::move(t));
}

std::unique_ptr<TileEncoding> DictionaryPass::take(std::size_t tile) {
  auto it = kept_.find(tile);
  if (it == kept_.end()) return nullptr;
  std::unique_ptr<TileEncoding> t = std::move(it->second);
  kept_.erase(it);
  kept_points_ -= t->points().points.size();
  return t;
}

engine::CodecParameters DictionaryPass::derive_parameters() {
  std::uint64_t own_total = 0;
  for (std::size_t tile : sample_) own_total += buckets_.counts(tile).own;
  engine::SpacingSamples pooled;
  for (std::size_t tile : sample_) {
    std::unique_ptr<TileEncoding> t = open(tile);
    const std::uint64_t own = t->points().own;
    const auto count = static_cast<std::size_t>(std::max<std::uint64_t>(1, kSpacingSamples * own / own_total));
    pooled.append(engine::sample_spacing(t->tree(), count, t->points().own));
    keep_or_drop(std::move(t));
  }
  // No points at all: the spacing of nothing, which only a given radius
  // turns into parameters (derive_parameters says so otherwise).
  const engine::SpacingEstimate estimate = pooled.estimate();
  engine::CodecOptions codec = options_.codec;
  engine::CodecParameters params = engine::derive_parameters(estimate, codec);
  if (!codec.radius && params.radius > buckets_.halo()) {
    // The halo was sized from the first points of the file; a sample that
    // asks for more would see clipped neighbourhoods at tile borders.
    codec.radius = buckets_.halo();
    params = engine::derive_parameters(estimate, codec);
  }
  return params;
}

engine::EncodedDictionary DictionaryPass::learn(const engine::CodecParameters& params, double& rms) {
  const std::size_t quota =
      sample_.empty() ? 0 : (options_.training_patches + sample_.size() - 1) / sample_.size();
  std::vector<Eigen::MatrixXd> parts;
  Eigen::Index columns = 0;
  for (std::size_t tile : sample_) {
    std::unique_ptr<TileEncoding> t = open(tile);
    t->prepare(params);
    parts.push_back(t->training_signals(quota));
    columns += parts.back().cols();
    keep_or_drop(std::move(t));
  }
  const engine::RadialGrid grid(params.bins, params.radius);
  Eigen::MatrixXd signals(grid.samples(), columns);
  Eigen::Index at = 0;
  for (const auto& p : parts) {
    signals.middleCols(at, p.cols()) = p;
    at += p.cols();
  }
  const Eigen::MatrixXd initial = engine::analytic_atoms(grid);
  engine::KsvdOptions ksvd;
  ksvd.atoms = params.atoms;
  ksvd.sparsity = params.sparsity;
  ksvd.iterations = options_.iterations;
  ksvd.target_rms = params.omp_error;
  ksvd.grow = options_.grow;
  ksvd.max_atoms = params.atoms;
  ksvd.grow_target_rms = params.omp_error;
  Eigen::MatrixXd atoms;
  if (signals.cols() > 0) {
    engine::KsvdResult result = engine::learn_dictionary(signals, ksvd, &initial);
    atoms = std::move(result.dictionary);
    rms = result.rms;
  }
  // Too few patches to learn from: the analytic atoms alone.
  if (atoms.cols() == 0) atoms = initial;
  return engine::encode_dictionary(atoms, params.bins, params.dictionary_bits);
}

}  // namespace sspc::streaming
