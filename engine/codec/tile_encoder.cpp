#include "engine/codec/tile_encoder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/codec/coefficient_quantizer.hpp"

namespace sspc::engine {

namespace {

// Tangent-plane area of a support, in units of R^2.
double support_area(const PatchSupport& support) {
  constexpr int kSteps = 64;
  double sum = 0;
  for (int k = 0; k < kSteps; ++k) {
    const double phi = (k + 0.5) * 2 * std::numbers::pi / kSteps;
    const double e = support.extent_at(std::cos(phi), std::sin(phi));
    sum += 0.5 * e * e;
  }
  return sum * 2 * std::numbers::pi / kSteps;
}

constexpr int kMinPointsForSurface = 3;

}  // namespace

bool density_level(const PatchSamples& samples, double radius, std::int32_t& level) {
  const double area = support_area(samples.support) * radius * radius;
  if (samples.inliers < kMinPointsForSurface || !(area > 0)) return false;
  const double spacing = std::sqrt(area / samples.inliers);
  const double l = std::round(kDensitySteps * std::log2(spacing / radius));
  level = static_cast<std::int32_t>(std::clamp(l, double(kMinDensityLevel), double(kMaxDensityLevel)));
  return true;
}

TileEncoder::TileEncoder(const CodecParameters& params, const TileInput& input)
    : params_(params),
      header_(input.header),
      own_points_(input.own_points),
      extractor_(input.tree, input.normals, params, input.header.origin) {}

std::size_t TileEncoder::select_seeds() {
  cells_ = extractor_.select_seeds(own_points_);
  patches_.assign(cells_.size(), SeedPatch{});
  records_.assign(cells_.size(), SeedRecord{});
  return cells_.size();
}

void TileEncoder::build_patches(std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    patches_[i] = extractor_.build(cells_[i]);
    SeedRecord& r = records_[i];
    r.cell = cells_[i];
    r.frame = patches_[i].frame_code;
    r.support = patches_[i].samples.support;
    r.empty = !density_level(patches_[i].samples, params_.radius, r.density_level);
  }
}

Eigen::VectorXd TileEncoder::weighted_heights(std::size_t i) const {
  const RadialGrid& grid = extractor_.grid();
  Eigen::VectorXd y(grid.samples());
  const auto& h = patches_[i].samples.heights;
  for (int s = 0; s < grid.samples(); ++s) y(s) = grid.weight(s) * h[s];
  return y;
}

Eigen::MatrixXd TileEncoder::training_signals(std::size_t max_count) const {
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < patches_.size(); ++i)
    if (!records_[i].empty) chosen.push_back(i);
  const std::size_t n = std::min(max_count, chosen.size());
  Eigen::MatrixXd y(extractor_.grid().samples(), static_cast<Eigen::Index>(n));
  const double stride = n ? static_cast<double>(chosen.size()) / n : 0;
  for (std::size_t k = 0; k < n; ++k)
    y.col(static_cast<Eigen::Index>(k)) = weighted_heights(chosen[static_cast<std::size_t>(k * stride)]);
  return y;
}

void TileEncoder::code_patches(const BatchOmp& omp, std::size_t begin, std::size_t end) {
  const CoefficientQuantizer quantizer(params_.coefficient_step, params_.dead_zone);
  const double k = static_cast<double>(extractor_.grid().samples());
  OmpOptions options;
  options.max_atoms = params_.sparsity;
  options.target_residual_sq = k * params_.omp_error * params_.omp_error;
  OmpWorkspace workspace;
  SparseCode code;
  for (std::size_t i = begin; i < end; ++i) {
    if (records_[i].empty) continue;
    const Eigen::VectorXd y = weighted_heights(i);
    omp.encode(y, options, code, workspace);
    QuantizedCode q = quantizer.quantize(code);
    if (q.atoms.size() < code.atoms.size() && !q.atoms.empty()) {
      // Atoms the dead zone removed: the survivors take up their share.
      omp.encode_with_support(y, q.atoms, code, workspace);
      q = quantizer.quantize(code);
    }
    records_[i].code = std::move(q);
  }
}

EncodedTile TileEncoder::finish() const {
  EncodedTile tile = encode_tile_streams(records_, params_);
  ByteWriter w;
  write_tile_header(w, header_);
  w.write_bytes(tile.payload);
  tile.payload = w.take();
  return tile;
}

}  // namespace sspc::engine
