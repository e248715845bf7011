#pragma once
// One tile of a generated relief scan taken through every engine stage once,
// in the order streaming/compressor.cpp runs them, so that each stage
// benchmark starts from the products of the stages before it. Single
// threaded, like one worker of the streaming layer.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "engine/codec/tile_encoder.hpp"
#include "engine/dictionary/batch_omp.hpp"
#include "engine/dictionary/ksvd.hpp"
#include "engine/geometry/kd_tree.hpp"
#include "engine/geometry/point_hash_grid.hpp"

namespace sspc::bench {

// The compressor's training sample and iteration count.
constexpr std::size_t kTrainingPatches = 4096;
constexpr int kDictionaryIterations = 5;

class TilePipeline {
 public:
  explicit TilePipeline(std::uint64_t points);
  TilePipeline(const TilePipeline&) = delete;
  TilePipeline& operator=(const TilePipeline&) = delete;

  std::size_t points() const { return xyz_.size() / 3; }
  const std::vector<double>& xyz() const { return xyz_; }
  // Over xyz(), cells of R as the streaming layer builds them.
  const engine::PointHashGrid& grid() const { return grid_; }
  const engine::CodecParameters& params() const { return params_; }
  const std::array<double, 3>& origin() const { return origin_; }
  engine::TileEncoder& encoder() { return *encoder_; }
  // Weighted height maps: the K-SVD sample, and every patch (what OMP codes).
  const Eigen::MatrixXd& training_signals() const { return training_; }
  const Eigen::MatrixXd& all_signals() const { return all_signals_; }
  const Eigen::MatrixXd& initial_atoms() const { return initial_atoms_; }
  engine::KsvdOptions ksvd_options(int iterations) const;
  engine::OmpOptions omp_options() const;
  const engine::BatchOmp& omp() const { return *omp_; }
  const Eigen::MatrixXd& dictionary() const { return dictionary_.atoms; }
  const engine::EncodedTile& tile() const { return tile_; }

 private:
  std::vector<double> xyz_;
  std::array<double, 3> origin_{};
  engine::CodecParameters params_;
  engine::PointHashGrid grid_;
  std::unique_ptr<engine::TileEncoder> encoder_;
  Eigen::MatrixXd training_, all_signals_, initial_atoms_;
  engine::EncodedDictionary dictionary_;
  std::unique_ptr<engine::BatchOmp> omp_;
  engine::EncodedTile tile_;
};

}  // namespace sspc::bench
