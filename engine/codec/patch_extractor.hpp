#pragma once
// Compression side of one tile up to the height maps: seeds (§4.1), their
// quantized positions and frames, and the resampled patches (§4.2), each in
// the frame the decoder will reconstruct. Thread-free; build() is const and
// may be called for different seeds concurrently.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/geometry/height_map_builder.hpp"
#include "engine/geometry/local_frame.hpp"
#include "engine/geometry/point_hash_grid.hpp"
#include "engine/geometry/radial_grid.hpp"

namespace sspc::engine {

using SeedCell = std::array<std::int32_t, 3>;  // seed position / seed_step

struct SeedPatch {
  SeedCell cell{};
  FrameCode frame_code;
  LocalFrame frame;      // decoded frame, origin = decoded seed position
  PatchSamples samples;  // heights in that frame and the support
};

class PatchExtractor {
 public:
  // xyz: the tile's points, 3*N; grid: over them; normals: empty or 3*N;
  // all must outlive this. origin: the tile's quantization origin (seed
  // cells are relative to it).
  PatchExtractor(std::span<const double> xyz, const PointHashGrid& grid, std::span<const float> normals,
                 const CodecParameters& params, const std::array<double, 3>& origin);

  // Dart-throwing seeds among the first `candidates` points, returned as
  // cells sorted in Morton order (the order of every per-seed stream).
  std::vector<SeedCell> select_seeds(std::size_t candidates);
  std::size_t uncovered_points() const { return uncovered_; }

  // What build() works in, kept by a caller that builds patch after patch
  // (HeightMapBuilder::Scratch says why).
  struct Scratch {
    std::vector<std::uint32_t> neighbors;
    std::vector<Eigen::Vector3d> local;
    HeightMapBuilder::Scratch heights;
  };
  SeedPatch build(const SeedCell& cell, Scratch& scratch) const;
  SeedPatch build(const SeedCell& cell) const {
    Scratch scratch;
    return build(cell, scratch);
  }

  std::span<const double> points() const { return xyz_; }
  const PointHashGrid& grid() const { return grid_; }
  const RadialGrid& radial_grid() const { return radial_; }

 private:
  LocalFrame frame_for(const Eigen::Vector3d& centre,
                       std::span<const std::uint32_t> neighbors,
                       FrameCode& code) const;

  std::span<const double> xyz_;
  std::span<const float> normals_;
  const CodecParameters& params_;
  Eigen::Vector3d origin_;
  const PointHashGrid& grid_;
  RadialGrid radial_;
  FrameQuantizer quantizer_;
  HeightMapBuilder builder_;
  std::size_t uncovered_ = 0;
};

// Decoded seed position of a cell.
Eigen::Vector3d seed_position(const SeedCell& cell, double step,
                              const Eigen::Vector3d& origin);

std::uint64_t morton_code(const SeedCell& cell);

}  // namespace sspc::engine
