#pragma once
// The surface of one tile as the decoder sees it: patches rebuilt from their
// records as D·X in their decoded frames, then sampled and cropped to the
// tile's region (paper §5). The decoder outputs these points; the encoder
// rebuilds the very same ones to find the input points they miss, so both
// sides run this one piece of code. Ranges are parallel-safe; it starts no
// threads.
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/output_sampling.hpp"
#include "engine/codec/seed_record.hpp"
#include "engine/codec/surface_sampler.hpp"
#include "engine/codec/tile_header.hpp"
#include "engine/geometry/radial_grid.hpp"

namespace sspc::engine {

// The step of seed r's lattice under `sampling` in a tile of patch radius
// `radius`: its stored R · 2^(ℓ/8), that times a scale, or one step.
double lattice_step(const SeedRecord& r, double radius, const OutputSampling& sampling);

class PatchReconstruction {
 public:
  // dictionary and the records must outlive the reconstruction;
  // dictionary: k by d decoded atoms. Movable until prepare_sampling().
  // sampling: the lattice each seed samples its surface on (the surface is
  // continuous, so any step works); by default each seed's stored density.
  PatchReconstruction(const CodecParameters& params, const Eigen::MatrixXd& dictionary,
                      const TileHeader& header, std::span<const SeedRecord> records,
                      const OutputSampling& sampling = OutputSampling::stored());

  std::size_t seed_count() const { return records_.size(); }
  void rebuild_patches(std::size_t begin, std::size_t end);
  // After every patch is rebuilt.
  void prepare_sampling();
  // Appends the points of seed i (interleaved xyz) that lie in the tile's region.
  void sample(std::size_t i, std::vector<double>& xyz) const;
  // Takes patch i out: it no longer emits, and after the next
  // prepare_sampling() no longer competes. Parallel-safe across seeds.
  void silence(std::size_t i) { patches_[i].emits = false; }
  // Per seed, 1 when it or a patch it competes with is marked in `silenced`:
  // the seeds whose points the next prepare_sampling() changes. Call it
  // before that.
  std::vector<std::uint8_t> changed_by_silencing(std::span<const std::uint8_t> silenced) const;

  const std::vector<DecodedPatch>& patches() const { return patches_; }

 private:
  double spacing_of(const SeedRecord& r) const { return lattice_step(r, params_.radius, sampling_); }

  CodecParameters params_;  // a copy: a tile's own are made for it
  const Eigen::MatrixXd& dictionary_;
  TileHeader header_;
  std::span<const SeedRecord> records_;
  OutputSampling sampling_;
  Eigen::Vector3d origin_;
  RadialGrid grid_;
  std::vector<DecodedPatch> patches_;
  std::unique_ptr<SurfaceSampler> sampler_;
};

// Decoded heights (unweighted) of a quantized code over the dictionary.
void heights_from_code(const Eigen::MatrixXd& dictionary, const RadialGrid& grid,
                       const QuantizedCode& code, double step, std::vector<float>& heights);

// How far a point may sit off a patch's surface and still be on it.
double sheet_tolerance(const CodecParameters& params);

}  // namespace sspc::engine
