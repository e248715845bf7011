#pragma once
// Resamples a neighbourhood, given in the patch's local frame, as heights on
// the radial grid (paper §4.2). A weighted quadratic fit carries the bulk of
// the shape and fills empty bins; the residual detail is averaged on a
// Cartesian lattice of step 2R/B, which also takes out much of the scanner
// noise. Points far off the fitted sheet (another layer of a thin part, an
// outlier) are rejected before the final fit.
#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/geometry/patch_support.hpp"
#include "engine/geometry/radial_grid.hpp"

namespace sspc::engine {

struct PatchSamples {
  std::vector<float> heights;  // grid.samples(), sample s = ring * B + angle
  PatchSupport support;
  int inliers = 0;
};

class HeightMapBuilder {
 public:
  explicit HeightMapBuilder(const RadialGrid& grid);
  // What build() works in, kept by a caller that builds patch after patch
  // so that a patch costs no allocation (under one heap arena, threads
  // that allocate wait on each other).
  struct Scratch {
    std::vector<double> weight, residual, sorted, sum, mass;
    std::vector<char> keep;
  };
  // local: (u, v, h) of every neighbour within the patch radius.
  void build(std::span<const Eigen::Vector3d> local, PatchSamples& out, Scratch& scratch) const;
  void build(std::span<const Eigen::Vector3d> local, PatchSamples& out) const;

 private:
  // What the last step reads at one sample of the grid: the quadric's
  // monomials there, and the residual lattice's cell and tent weights. They
  // depend on the grid alone, so every patch shares them.
  struct SampleTerms {
    Eigen::Matrix<double, 6, 1> monomials;
    int corner = 0;  // lattice node at the cell's low corner
    std::array<double, 4> tent{};
  };

  const RadialGrid& grid_;
  std::vector<SampleTerms> samples_;  // grid_.samples() of them
};

}  // namespace sspc::engine
