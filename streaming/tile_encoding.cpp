#include "streaming/tile_encoding.hpp"

#include <algorithm>
#include <cmath>

#include "engine/codec/tile_coding_stages.hpp"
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

TileEncoding::TileEncoding(TilePoints points, const CloudFrame& frame)
    : points_(std::move(points)), frame_(frame), tree_(points_.points.xyz) {}

void TileEncoding::prepare(const engine::CodecParameters& params) {
  header_ = tile_header_for(points_.box, frame_, params.seed_step, params.radius);
  encoder_ = std::make_unique<engine::TileEncoder>(
      params, engine::TileInput{tree_, points_.points.normals, header_, points_.own});
  const std::size_t seeds = encoder_->select_seeds();
  for_seed_chunks(seeds, [&](std::size_t, std::size_t b, std::size_t e) { encoder_->build_patches(b, e); });
}

Eigen::MatrixXd TileEncoding::training_signals(std::size_t count) const {
  return encoder_->training_signals(count);
}

engine::EncodedTile TileEncoding::code(const engine::BatchOmp& omp) {
  return engine::code_tile(*encoder_, omp, SeedChunkRanges{});
}

}  // namespace sspc::streaming
