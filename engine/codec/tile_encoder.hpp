#pragma once
// Compresses one tile to bytes. The stages are separate calls so that the
// caller (streaming/) can run the per-seed ones in parallel over disjoint
// seed ranges; the engine itself starts no threads. Order:
//   select_seeds → build_patches(ranges) → [dictionary learned by the caller
//   from training_signals()] → code_patches(ranges) → finish.
#include <array>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/patch_extractor.hpp"
#include "engine/codec/seed_record.hpp"
#include "engine/codec/tile_header.hpp"
#include "engine/codec/tile_streams.hpp"
#include "engine/dictionary/batch_omp.hpp"

namespace sspc::engine {

struct TileInput {
  // Over the tile's own points first, then its halo; must outlive the encoder.
  const PointKdTree& tree;
  std::span<const float> normals;  // empty or 3*N
  TileHeader header;               // seed cell origin and the region the tile owns
  // Points [0, own_points) may become seeds and must be covered; the rest
  // only lends patches near the border their whole neighbourhood.
  std::size_t own_points = std::numeric_limits<std::size_t>::max();
};

class TileEncoder {
 public:
  TileEncoder(const CodecParameters& params, const TileInput& input);

  std::size_t select_seeds();
  std::size_t seed_count() const { return cells_.size(); }
  std::size_t uncovered_points() const { return extractor_.uncovered_points(); }

  void build_patches(std::size_t begin, std::size_t end);
  // Weighted height maps (k by n) of up to max_count patches spread evenly
  // over the seed order, for learning the dictionary.
  Eigen::MatrixXd training_signals(std::size_t max_count) const;
  // omp: over the decoded dictionary.
  void code_patches(const BatchOmp& omp, std::size_t begin, std::size_t end);
  // The payload: tile header, then the streams.
  EncodedTile finish() const;

  // Heights of patch i in the weighted domain (what the dictionary codes).
  Eigen::VectorXd weighted_heights(std::size_t i) const;

 private:
  const CodecParameters& params_;
  TileHeader header_;
  std::size_t own_points_;
  PatchExtractor extractor_;
  std::vector<SeedCell> cells_;
  std::vector<SeedPatch> patches_;
  std::vector<SeedRecord> records_;
};

// Output lattice spacing level of a patch with `inliers` points over its
// support (tangent-plane area), so decoded density follows the input's.
bool density_level(const PatchSamples& samples, double radius, std::int32_t& level);

}  // namespace sspc::engine
