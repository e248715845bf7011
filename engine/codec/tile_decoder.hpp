#pragma once
// Decompresses one tile (paper §5), mirroring TileEncoder: parse the
// streams → rebuild patches as D·X (ranges, parallel-safe) → prepare the
// sampler → sample points per seed (ranges, parallel-safe). The engine itself
// starts no threads.
#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/seed_record.hpp"
#include "engine/codec/surface_sampler.hpp"
#include "engine/codec/tile_header.hpp"
#include "engine/geometry/radial_grid.hpp"

namespace sspc::engine {

class TileDecoder {
 public:
  // dictionary: k by d decoded atoms; payload: tile header and streams;
  // context names the tile in errors.
  TileDecoder(const CodecParameters& params, const Eigen::MatrixXd& dictionary,
              std::span<const std::uint8_t> payload, std::string context);

  std::size_t seed_count() const { return records_.size(); }
  void rebuild_patches(std::size_t begin, std::size_t end);
  void prepare_sampling();
  // Appends the points of seed i (interleaved xyz) that lie in the tile's
  // region.
  void sample(std::size_t i, std::vector<double>& xyz) const;

  const TileHeader& header() const { return header_; }
  const std::vector<DecodedPatch>& patches() const { return patches_; }

 private:
  const CodecParameters& params_;
  const Eigen::MatrixXd& dictionary_;
  TileHeader header_;
  Eigen::Vector3d origin_;
  RadialGrid grid_;
  std::vector<SeedRecord> records_;
  std::vector<DecodedPatch> patches_;
  std::unique_ptr<SurfaceSampler> sampler_;
};

// Decoded heights (unweighted) of a quantized code over the dictionary.
void heights_from_code(const Eigen::MatrixXd& dictionary, const RadialGrid& grid,
                       const QuantizedCode& code, double step, std::vector<float>& heights);

// How far a point may sit off a patch's surface and still be on it.
double sheet_tolerance(const CodecParameters& params);

}  // namespace sspc::engine
