#pragma once
// The surface of one tile as the decoder sees it: patches rebuilt from their
// records as D·X in their decoded frames, then sampled and cropped to the
// tile's region (paper §5). The decoder outputs these points; the encoder
// rebuilds the very same ones to find the input points they miss, so both
// sides run this one piece of code. Ranges are parallel-safe; it starts no
// threads.
#include <array>
#include <cstdint>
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

// Per seed, the silenced patches it competed with (rows of a CSR table).
struct SilencedCompetitors {
  std::vector<std::uint8_t> changed;  // per seed: silenced itself or any in its row
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> seeds;

  std::span<const std::uint32_t> of(std::size_t i) const {
    return std::span<const std::uint32_t>(seeds).subspan(offsets[i], offsets[i + 1] - offsets[i]);
  }
};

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
  // Before the first prepare_sampling() (Internal after it).
  void rebuild_patches(std::size_t begin, std::size_t end);
  // After every patch is rebuilt; again after silencing patches, when the
  // sampler before knows their neighbourhoods and bounds already.
  void prepare_sampling();
  // Appends the points of seed i (interleaved xyz) that lie in the tile's
  // region; with lattice_index, the lattice point of each too.
  void sample(std::size_t i, std::vector<double>& xyz, std::vector<std::uint32_t>* lattice_index = nullptr) const;
  // Takes patch i out: it no longer emits, and after the next
  // prepare_sampling() no longer competes. Parallel-safe across seeds.
  void silence(std::size_t i) { patches_[i].emits = false; }
  // Per seed, the patches marked in `silenced` among those it competes
  // with: the seeds whose points the next prepare_sampling() changes are
  // those with any, and the silenced. Call it before that.
  SilencedCompetitors silenced_competitors(std::span<const std::uint8_t> silenced) const;
  // After silencing the patches silenced.of(i) and prepare_sampling(): what
  // sample(i) gives, from the points `earlier` that sample(i, ..,
  // lattice_index) gave before them, sampling again only where they
  // competed (SurfaceSampler::resample).
  void resample(std::size_t i, std::span<const std::uint32_t> silenced, const SurfaceSampler::EarlierPoints& earlier,
                std::vector<double>& xyz, std::vector<std::uint32_t>* lattice_index = nullptr) const;

  const std::vector<DecodedPatch>& patches() const { return patches_; }

 private:
  double spacing_of(const SeedRecord& r) const { return lattice_step(r, params_.radius, sampling_); }
  std::array<double, 2> shift_of_seed(std::size_t i) const;
  // Drops the points from `first` on (and their lattice indices) that lie
  // outside the tile's region.
  void keep_region(std::size_t first, std::vector<double>& xyz, std::vector<std::uint32_t>* lattice_index) const;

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
// The same, summing in `sum`, which a caller reuses from patch to patch.
void heights_from_code(const Eigen::MatrixXd& dictionary, const RadialGrid& grid, const QuantizedCode& code,
                       double step, std::vector<float>& heights, Eigen::VectorXd& sum);

// How far a point may sit off a patch's surface and still be on it.
double sheet_tolerance(const CodecParameters& params);

}  // namespace sspc::engine
