#pragma once
// The `city` synthetic cloud: a survey of the city of city_scene.hpp,
// streamed lot by lot, sheet by sheet (city_sheets.hpp), with memory that
// does not depend on the point count.
//
// The city grows with the count: it has about points x spacing^2 /
// kNominalLotArea lots (a square number of them, at least one), so the
// sample spacing stays near the requested one (default 4 cm, that of a
// mobile mapping survey) and the area is proportional to the count. Exactly
// `points` points come out: each lot's share is proportional to its surface
// area, each sheet's share of its lot likewise (integer areas, exact
// integer rounding), and a sheet of k points puts them in k of the cells of
// a near-square grid over it, chosen evenly, jittered within the cell. Noise
// is Gaussian along the surface normal; a small share are off-surface
// returns. Every decision is a function of (seed, lot, sheet, index), so the
// output is bit-identical whatever the block size and on every machine.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/point_block.hpp"
#include "tools/synth/city_scene.hpp"
#include "tools/synth/city_sheets.hpp"

namespace sspc::tools {

// Surface area of an average lot (ground, roof, facades, furniture), m^2.
inline constexpr double kNominalLotArea = 2500.0;
inline constexpr double kDefaultCitySpacing = 0.04;
inline constexpr double kMinCitySpacing = 0.01, kMaxCitySpacing = 1.0;

struct CityScanOptions {
  std::uint64_t points = 0;  // exactly this many come out, in [1, kMaxScanPoints]
  std::uint64_t seed = 1;
  double spacing = kDefaultCitySpacing;  // target sample spacing, metres
  double noise = -1;                     // sigma along the normal, metres; negative: 0.1 x spacing
  double outlier_share = 0.0005;         // in [0, 0.5]
};

// Lots per side of the city for `points` at `spacing`.
std::uint64_t city_lots_per_side(std::uint64_t points, double spacing);

class CityScanGenerator {
 public:
  // Throws sspc::Error(InvalidArgument) for options out of range.
  explicit CityScanGenerator(const CityScanOptions& options);

  // Replaces the contents of `block` with the next up to `max_points`
  // points (no normals); returns how many, 0 once all were produced.
  std::size_t next(io::PointBlock& block, std::size_t max_points);

  std::uint64_t points() const { return points_; }
  std::uint64_t emitted() const { return emitted_; }
  const CityScene& scene() const { return scene_; }
  PlaneRect extent() const { return scene_.extent(); }
  // Mean spacing actually achieved: sqrt(surface area / points).
  double spacing() const;
  double noise() const { return noise_; }
  double surface_area() const { return static_cast<double>(total_weight_) * 1e-4; }
  // What the walk holds: one lot's sheets and their point budgets, never
  // more than kLotSheets entries whatever the count.
  std::size_t state_capacity() const { return sheets_.capacity() + budgets_.capacity(); }

 private:
  void enter_lot(std::uint64_t index);
  void enter_sheet(std::size_t sheet);
  void emit(io::PointBlock& block);

  CityScene scene_;
  std::uint64_t points_;
  std::uint64_t key_;
  double noise_;
  double outlier_share_;
  std::uint64_t total_weight_ = 0;  // surface area of the city, cm^2
  // Walk state: the lot, its sheets and budgets, the sheet's grid.
  std::uint64_t lot_index_ = 0;
  std::uint64_t weight_before_ = 0;  // area of the lots before this one
  CityLot lot_;
  std::vector<CitySheet> sheets_;
  std::vector<std::uint64_t> budgets_;
  std::size_t sheet_ = 0;
  std::uint64_t in_sheet_ = 0;
  std::uint64_t grid_cols_ = 1, grid_cells_ = 1;
  std::uint64_t emitted_ = 0;
};

}  // namespace sspc::tools
