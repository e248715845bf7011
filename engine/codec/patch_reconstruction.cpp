#include "engine/codec/patch_reconstruction.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>

#include "engine/codec/patch_extractor.hpp"
#include "engine/geometry/local_frame.hpp"
#include "error/error.hpp"

namespace sspc::engine {

double sheet_tolerance(const CodecParameters& params) {
  return std::max(params.radius / 8, 4 * params.target_error);
}

void heights_from_code(const Eigen::MatrixXd& dictionary, const RadialGrid& grid,
                       const QuantizedCode& code, double step, std::vector<float>& heights) {
  Eigen::VectorXd sum;
  heights_from_code(dictionary, grid, code, step, heights, sum);
}

void heights_from_code(const Eigen::MatrixXd& dictionary, const RadialGrid& grid, const QuantizedCode& code,
                       double step, std::vector<float>& heights, Eigen::VectorXd& y) {
  y.setZero(dictionary.rows());
  for (std::size_t k = 0; k < code.atoms.size(); ++k)
    y.noalias() += (code.levels[k] * step) * dictionary.col(code.atoms[k]);
  heights.resize(static_cast<std::size_t>(grid.samples()));
  for (int s = 0; s < grid.samples(); ++s)
    heights[s] = static_cast<float>(y(s) / grid.weight(s));
}

PatchReconstruction::PatchReconstruction(const CodecParameters& params,
                                         const Eigen::MatrixXd& dictionary,
                                         const TileHeader& header,
                                         std::span<const SeedRecord> records,
                                         const OutputSampling& sampling)
    : params_(params),
      dictionary_(dictionary),
      header_(header),
      records_(records),
      sampling_(sampling),
      origin_(header.origin[0], header.origin[1], header.origin[2]),
      grid_(params.bins, params.radius),
      patches_(records.size()) {}

void PatchReconstruction::rebuild_patches(std::size_t begin, std::size_t end) {
  if (sampler_) throw Error(ErrorCode::Internal, "patches rebuilt after their sampling was prepared");
  const FrameQuantizer quantizer(params_.normal_bits, params_.angle_bits);
  Eigen::VectorXd sum;
  for (std::size_t i = begin; i < end; ++i) {
    const SeedRecord& r = records_[i];
    DecodedPatch& p = patches_[i];
    p.frame = quantizer.decode(r.frame);
    p.frame.origin = seed_position(r.cell, params_.seed_step, origin_);
    p.support = r.support;
    p.emits = !r.empty;
    heights_from_code(dictionary_, grid_, r.code, params_.coefficient_step, p.heights, sum);
  }
}

namespace {

// Shifts of a seed's lattice at a requested spacing: the centres of a
// 4 x 4 grid over a lattice cell, one drawn from the seed's cell alone
// (splitmix64), so a seed shifts its lattice the same way whichever tiles
// are decoded. Sixteen shifts spread a patch's count as evenly as any shift
// would, and sixteen lattices can be made once per tile.
constexpr int kShiftsPerAxis = 4;

std::array<double, 2> shift_of(std::uint64_t k) {
  return {(static_cast<double>(k % kShiftsPerAxis) + 0.5) / kShiftsPerAxis,
          (static_cast<double>(k / kShiftsPerAxis) + 0.5) / kShiftsPerAxis};
}

std::array<double, 2> lattice_shift(const SeedCell& cell) {
  std::uint64_t z = 0x9E3779B97F4A7C15u;
  for (const std::int32_t c : cell) z = (z ^ static_cast<std::uint32_t>(c)) * 0xBF58476D1CE4E5B9u;
  z ^= z >> 31;
  z *= 0x94D049BB133111EBu;
  z ^= z >> 29;
  return shift_of(z % (kShiftsPerAxis * kShiftsPerAxis));
}

}  // namespace

double lattice_step(const SeedRecord& r, double radius, const OutputSampling& sampling) {
  if (sampling.kind == OutputSampling::Kind::Uniform) return sampling.value;
  const double stored = radius * std::exp2(static_cast<double>(r.density_level) / kDensitySteps);
  return sampling.kind == OutputSampling::Kind::Scaled ? stored * sampling.value : stored;
}

void PatchReconstruction::prepare_sampling() {
  // Silencing leaves the patches as they were but for which emit.
  sampler_ = sampler_ ? std::make_unique<SurfaceSampler>(*sampler_, patches_)
                      : std::make_unique<SurfaceSampler>(patches_, grid_, sheet_tolerance(params_));
  if (sampling_.kind == OutputSampling::Kind::Uniform) {
    for (std::uint64_t k = 0; k < kShiftsPerAxis * kShiftsPerAxis; ++k)
      sampler_->add_lattice(sampling_.value, shift_of(k));
    return;
  }
  const bool shifted = !sampling_.is_stored();
  for (std::size_t i = 0; i < records_.size(); ++i)
    if (patches_[i].emits)
      sampler_->add_lattice(spacing_of(records_[i]),
                            shifted ? lattice_shift(records_[i].cell) : std::array<double, 2>{0, 0});
}

SilencedCompetitors PatchReconstruction::silenced_competitors(std::span<const std::uint8_t> silenced) const {
  const auto is_silenced = [&](std::size_t c) { return c < silenced.size() && silenced[c]; };
  SilencedCompetitors out;
  out.changed.assign(patches_.size(), 0);
  for (std::size_t i = 0; i < patches_.size(); ++i) {
    for (const std::uint32_t c : sampler_->competitors(i))
      if (is_silenced(c)) out.seeds.push_back(c);
    out.offsets.push_back(static_cast<std::uint32_t>(out.seeds.size()));
    out.changed[i] = is_silenced(i) || !out.of(i).empty();
  }
  return out;
}

// At a requested spacing each seed's lattice is shifted off the seed: a
// lattice through the seed always holds the seed's own point, which
// counts too many points on the small regions a coarse lattice barely
// covers; a shift drawn evenly over a cell makes a patch's count its
// owned area / spacing² on average (a 5 M city at 4 stored spacings:
// 389,065 points rather than 408,279). The stored density keeps the
// lattice of docs/format.md, which the encoder rebuilds.
std::array<double, 2> PatchReconstruction::shift_of_seed(std::size_t i) const {
  return sampling_.is_stored() ? std::array<double, 2>{0, 0} : lattice_shift(records_[i].cell);
}

void PatchReconstruction::sample(std::size_t i, std::vector<double>& xyz,
                                 std::vector<std::uint32_t>* lattice_index) const {
  if (!patches_[i].emits) return;
  const std::size_t first = xyz.size();
  sampler_->sample(i, spacing_of(records_[i]), xyz, shift_of_seed(i), lattice_index);
  keep_region(first, xyz, lattice_index);
}

void PatchReconstruction::resample(std::size_t i, std::span<const std::uint32_t> silenced,
                                   const SurfaceSampler::EarlierPoints& earlier, std::vector<double>& xyz,
                                   std::vector<std::uint32_t>* lattice_index) const {
  if (!patches_[i].emits) return;
  const std::size_t first = xyz.size();
  sampler_->resample(i, spacing_of(records_[i]), shift_of_seed(i), silenced, earlier, xyz, lattice_index);
  // The kept points were in the region and are again: the test is the same.
  keep_region(first, xyz, lattice_index);
}

void PatchReconstruction::keep_region(std::size_t first, std::vector<double>& xyz,
                                      std::vector<std::uint32_t>* lattice_index) const {
  // Compacting in place; the lattice indices, one per point, alike.
  const std::size_t first_index = lattice_index ? lattice_index->size() - (xyz.size() - first) / 3 : 0;
  std::size_t kept = first;
  for (std::size_t p = first; p < xyz.size(); p += 3) {
    if (!header_.contains(&xyz[p])) continue;
    for (int a = 0; a < 3; ++a) xyz[kept + a] = xyz[p + a];
    if (lattice_index) (*lattice_index)[first_index + (kept - first) / 3] = (*lattice_index)[first_index + (p - first) / 3];
    kept += 3;
  }
  xyz.resize(kept);
  if (lattice_index) lattice_index->resize(first_index + (kept - first) / 3);
}

}  // namespace sspc::engine
