#pragma once
// One tile of the out-of-core pipeline from its bucket points to its
// payload: the grid over own and halo points, the engine's stages with
// the per-seed ones in parallel over fixed seed chunks, and the tile header
// that makes the tile decodable on its own.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <memory_resource>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/tile_encoder.hpp"
#include "engine/codec/tile_header.hpp"
#include "engine/dictionary/batch_omp.hpp"
#include "engine/geometry/point_hash_grid.hpp"
#include "engine/geometry/spacing_estimator.hpp"
#include "io/point_block.hpp"
#include "streaming/tile_layout.hpp"

namespace sspc::streaming {

// What the whole input shares: its box, the quantization lattice and the
// width of the tiles' halos.
struct CloudFrame {
  std::array<double, 3> bbox_min{};
  std::array<double, 3> bbox_max{};
  std::array<double, 3> origin{};  // of the seed lattice; at or below every region
  double halo = 0;                 // about 1.5 R, from pass 1's probe; R when given
};

// A tile's points as loaded from its buckets: own points first, then halo.
struct TilePoints {
  std::size_t tile = 0;  // in the tile layout
  TileBox box;
  io::PointBlock points;
  std::size_t own = 0;
};

// The region a tile owns: its x-y box, half-open inside the layout; on the
// outer sides and in z it reaches `margin` past the cloud's box, so points a
// patch puts just outside the input's extent are still someone's.
engine::TileHeader tile_header_for(const TileBox& box, const CloudFrame& frame, double seed_step,
                                   double margin);

// A tile in the making. Holds the grid and the engine's encoder, which
// refer to the points: they must stay put while it lives.
class TileEncoding {
 public:
  // Puts the points in their canonical order (engine/geometry/
  // canonical_order.hpp), so that the tile's bytes follow from its point
  // set alone, whatever order the input held them in. memory: where the
  // grids and the encoder's large arrays come from (a job's
  // LargeBlockCache); it must outlive the encoding.
  TileEncoding(TilePoints points, const CloudFrame& frame,
               std::pmr::memory_resource* memory = std::pmr::get_default_resource());
  TileEncoding(const TileEncoding&) = delete;
  TileEncoding& operator=(const TileEncoding&) = delete;

  // In the canonical order.
  const TilePoints& points() const { return points_; }
  // The points, moved out in the order they were given: the encoding is
  // done with (destroy it next).
  TilePoints release_points() &&;
  // Spacing measures of `count` of its own points, for the parameters.
  engine::SpacingSamples spacing_samples(std::size_t count);
  // Height-map misfits of `count` of its own points' discs of `radius`
  // (engine/geometry/height_map_misfit.hpp).
  std::vector<double> height_map_misfits(double radius, int bins, double noise, std::size_t count);

  // The radius scale the tile's own density asks for under `params`, that
  // density's radius times `growth`; with `grow_where_flat`, a half octave
  // more where its surface stays flat over that wider radius. At most the
  // halo its points were bucketed with (see radius_scale_for).
  int radius_scale(const engine::CodecParameters& params, double growth = 1, bool grow_where_flat = false);
  // Seeds and every patch, per-seed stages in parallel, at the container's
  // radius times 2^(radius_scale / 2).
  void prepare(const engine::CodecParameters& params, int radius_scale = 0);
  bool prepared() const { return encoder_ != nullptr; }
  // Weighted height maps of up to `count` non-empty patches spread over the
  // seed order (prepare() first).
  Eigen::MatrixXd training_signals(std::size_t count) const;
  // Sparse codes in parallel, the points they miss, then the payload, for
  // the container's dictionary (`omp`) and its size in `container` (a tile
  // kept from the dictionary pass was prepared before that size was known).
  // keep_surface: the decoder's surface points in the result too
  // (engine::code_tile).
  engine::EncodedTile code(const engine::BatchOmp& omp, const engine::CodecParameters& container,
                           bool keep_surface = false);

  std::size_t seed_count() const { return encoder_ ? encoder_->seed_count() : 0; }
  std::size_t uncovered() const { return encoder_ ? encoder_->uncovered_points() : 0; }
  const engine::TileHeader& header() const { return header_; }

 private:
  TilePoints points_;
  std::vector<std::uint32_t> given_order_;  // points_ index k was given at given_order_[k]
  CloudFrame frame_;
  std::pmr::memory_resource* memory_;
  // Built for the first query, at the patch scale where it is known.
  const engine::PointHashGrid& grid_near(double cell);
  std::unique_ptr<engine::PointHashGrid> grid_;
  engine::TileHeader header_;
  engine::CodecParameters params_;  // the container's, with the tile's own radius
  std::unique_ptr<engine::TileEncoder> encoder_;
};

}  // namespace sspc::streaming
