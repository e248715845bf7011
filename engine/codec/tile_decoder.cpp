#include "engine/codec/tile_decoder.hpp"

#include <cmath>

#include "engine/codec/patch_extractor.hpp"
#include "engine/codec/tile_streams.hpp"
#include "engine/geometry/local_frame.hpp"
#include "error/error.hpp"

namespace sspc::engine {

namespace {
constexpr double kMaxTilePoints = 4294967296.0;  // the container's per-tile limit
}  // namespace

double sheet_tolerance(const CodecParameters& params) {
  return std::max(params.radius / 8, 4 * params.target_error);
}

void heights_from_code(const Eigen::MatrixXd& dictionary, const RadialGrid& grid,
                       const QuantizedCode& code, double step, std::vector<float>& heights) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(dictionary.rows());
  for (std::size_t k = 0; k < code.atoms.size(); ++k)
    y.noalias() += (code.levels[k] * step) * dictionary.col(code.atoms[k]);
  heights.resize(static_cast<std::size_t>(grid.samples()));
  for (int s = 0; s < grid.samples(); ++s)
    heights[s] = static_cast<float>(y(s) / grid.weight(s));
}

TileDecoder::TileDecoder(const CodecParameters& params, const Eigen::MatrixXd& dictionary,
                         std::span<const std::uint8_t> payload, std::string context)
    : params_(params), dictionary_(dictionary), grid_(params.bins, params.radius) {
  if (dictionary.rows() != grid_.samples() || dictionary.cols() != params.atoms)
    throw Error(ErrorCode::Corrupted, context + ": dictionary does not match the parameters");
  const std::span<const std::uint8_t> streams = tile_streams_part(payload, context);
  ByteReader head(payload.first(kTileHeaderSize), context);
  header_ = read_tile_header(head);
  origin_ = Eigen::Vector3d(header_.origin[0], header_.origin[1], header_.origin[2]);
  records_ = decode_tile_streams(streams, params, context);
  // The lattice bounds what a patch can emit: refuse before sampling a
  // payload that would exceed what a tile may hold.
  double bound = 0;
  for (const SeedRecord& r : records_)
    if (!r.empty) bound += 4 * std::exp2(-2.0 * r.density_level / kDensitySteps) + 4;
  if (bound > kMaxTilePoints)
    throw Error(ErrorCode::LimitExceeded, context + ": densities ask for up to " +
                                              std::to_string(static_cast<std::uint64_t>(bound)) +
                                              " points, over the limit of a tile");
  patches_.resize(records_.size());
}

void TileDecoder::rebuild_patches(std::size_t begin, std::size_t end) {
  const FrameQuantizer quantizer(params_.normal_bits, params_.angle_bits);
  for (std::size_t i = begin; i < end; ++i) {
    const SeedRecord& r = records_[i];
    DecodedPatch& p = patches_[i];
    p.frame = quantizer.decode(r.frame);
    p.frame.origin = seed_position(r.cell, params_.seed_step, origin_);
    p.support = r.support;
    heights_from_code(dictionary_, grid_, r.code, params_.coefficient_step, p.heights);
  }
}

void TileDecoder::prepare_sampling() {
  sampler_ = std::make_unique<SurfaceSampler>(patches_, grid_, sheet_tolerance(params_));
}

void TileDecoder::sample(std::size_t i, std::vector<double>& xyz) const {
  const SeedRecord& r = records_[i];
  if (r.empty) return;
  const double spacing = params_.radius * std::exp2(static_cast<double>(r.density_level) / kDensitySteps);
  const std::size_t first = xyz.size();
  sampler_->sample(i, spacing, xyz);
  // Keep only the region's points, compacting in place.
  std::size_t kept = first;
  for (std::size_t p = first; p < xyz.size(); p += 3) {
    if (!header_.contains(&xyz[p])) continue;
    for (int a = 0; a < 3; ++a) xyz[kept + a] = xyz[p + a];
    kept += 3;
  }
  xyz.resize(kept);
}

}  // namespace sspc::engine
