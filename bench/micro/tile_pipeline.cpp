#include "bench/micro/tile_pipeline.hpp"

#include <algorithm>
#include <limits>

#include "engine/codec/analytic_atoms.hpp"
#include "engine/codec/tile_coding_stages.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "io/point_block.hpp"
#include "tools/synth/relief_scan.hpp"

namespace sspc::bench {

namespace {

std::vector<double> relief_points(std::uint64_t count) {
  tools::ReliefScanOptions options;
  options.points = count;
  tools::ReliefScanGenerator generator(options);
  std::vector<double> xyz;
  xyz.reserve(3 * count);
  io::PointBlock block;
  while (generator.next(block, 1 << 16) > 0) xyz.insert(xyz.end(), block.xyz.begin(), block.xyz.end());
  return xyz;
}

std::array<double, 3> lower_corner(const std::vector<double>& xyz) {
  std::array<double, 3> lo;
  lo.fill(std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < xyz.size(); ++i) lo[i % 3] = std::min(lo[i % 3], xyz[i]);
  return lo;
}

}  // namespace

TilePipeline::TilePipeline(std::uint64_t points)
    : xyz_(relief_points(points)),
      origin_(lower_corner(xyz_)),
      params_(engine::derive_parameters(engine::estimate_spacing(engine::PointKdTree(xyz_)), {})),
      grid_(xyz_, params_.radius / 2) {
  // One tile owning everything: the region reaches far past the cloud.
  constexpr double kFar = 1e300;
  const engine::TileHeader header{origin_, {-kFar, -kFar, -kFar}, {kFar, kFar, kFar}};
  encoder_ = std::make_unique<engine::TileEncoder>(params_, engine::TileInput{xyz_, grid_, {}, header});
  const std::size_t seeds = encoder_->select_seeds();
  encoder_->build_patches(0, seeds);
  training_ = engine::training_signals(*encoder_, kTrainingPatches, engine::SerialRanges{});
  all_signals_ = engine::training_signals(*encoder_, seeds, engine::SerialRanges{});
  initial_atoms_ = engine::analytic_atoms(engine::RadialGrid(params_.bins, params_.radius));
  const engine::KsvdResult learned =
      engine::learn_dictionary(training_, ksvd_options(kDictionaryIterations), &initial_atoms_);
  dictionary_ = engine::encode_dictionary(learned.dictionary, params_.bins, params_.dictionary_bits);
  params_.atoms = static_cast<int>(dictionary_.atoms.cols());
  params_.sparsity = std::min(params_.sparsity, params_.atoms);
  omp_ = std::make_unique<engine::BatchOmp>(dictionary_.atoms);
  encoder_->code_patches(*omp_, 0, seeds);
  tile_ = encoder_->finish();
}

engine::KsvdOptions TilePipeline::ksvd_options(int iterations) const {
  engine::KsvdOptions options;
  options.atoms = params_.atoms;
  options.sparsity = params_.sparsity;
  options.iterations = iterations;
  options.target_rms = params_.omp_error;
  return options;
}

engine::OmpOptions TilePipeline::omp_options() const {
  engine::OmpOptions options;
  options.max_atoms = params_.sparsity;
  const double samples = static_cast<double>(all_signals_.rows());
  options.target_residual_sq = samples * params_.omp_error * params_.omp_error;
  return options;
}

}  // namespace sspc::bench
