#pragma once
// Seed selection (paper §4.1): a dart-throwing cover of the cloud by R-balls.
// A point whose R-ball holds fewer than `min_neighbors` points never becomes
// a seed, so isolated outliers create no patch; they stay uncovered unless a
// real seed lies within R.
#include <cstdint>
#include <span>
#include <vector>

#include "engine/geometry/point_hash_grid.hpp"

namespace sspc::engine {

struct SeedSelection {
  std::vector<std::uint32_t> seeds;   // point indices, in selection order
  std::vector<std::uint8_t> covered;  // per point: within R of some seed
  std::size_t uncovered = 0;          // candidates left out (outliers)
};

class SeedSelector {
 public:
  SeedSelector(double radius, int min_neighbors)
      : radius_(radius), min_neighbors_(min_neighbors) {}
  // xyz: 3*N doubles, the points of `grid`. Only the first `candidates`
  // may become seeds, and only they must be covered: the rest is a tile's
  // halo, there so that seeds near the border count their whole
  // neighbourhood.
  SeedSelection select(std::span<const double> xyz, const PointHashGrid& grid,
                       std::size_t candidates) const;
  SeedSelection select(std::span<const double> xyz, const PointHashGrid& grid) const {
    return select(xyz, grid, grid.size());
  }

 private:
  double radius_;
  int min_neighbors_;
};

}  // namespace sspc::engine
