// A patch's density level moved so that its count matches the input points
// it stands for.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "engine/codec/density_balance.hpp"
#include "engine/codec/seed_record.hpp"

using sspc::engine::balanced_density_level;
using sspc::engine::kDensitySteps;
using sspc::engine::kMaxDensityLevel;
using sspc::engine::kMinDensityLevel;
using sspc::engine::kNoSurfacePoint;
using sspc::engine::points_stood_for;

TEST_CASE("a patch's level moves by its count's ratio, half an octave of spacing per octave of count",
          "[codec][density]") {
  CHECK(balanced_density_level(-10, 400, 400) == -10);
  // Twice the points: spacing times √2, kDensitySteps / 2 levels coarser.
  CHECK(balanced_density_level(-10, 800, 400) == -10 + kDensitySteps / 2);
  CHECK(balanced_density_level(-10, 400, 800) == -10 - kDensitySteps / 2);
  // 1.35 times: 4 log2 1.35 = 1.73 rounds to 2 levels.
  CHECK(balanced_density_level(-10, 135, 100) == -8);
  // Within rounding of a level (1.08 times is 0.44 of one): kept.
  CHECK(balanced_density_level(-10, 108, 100) == -10);
}

TEST_CASE("a patch that stands for nothing is coarsest; one that emits nothing keeps its level", "[codec][density]") {
  CHECK(balanced_density_level(-10, 50, 0) == kMaxDensityLevel);
  CHECK(balanced_density_level(-10, 0, 50) == -10);
  CHECK(balanced_density_level(kMaxDensityLevel - 1, 1000, 1) == kMaxDensityLevel);
  CHECK(balanced_density_level(kMinDensityLevel + 1, 1, 1000) == kMinDensityLevel);
}

TEST_CASE("input points count for the seed whose surface point is nearest", "[codec][density]") {
  // Seed 0 owns surface points 0..2, seed 1 none, seed 2 points 3..6.
  const std::vector<std::size_t> ends{3, 3, 7};
  const std::vector<std::uint32_t> nearest{0, 2, 3, 6, 6, kNoSurfacePoint, 1};
  CHECK(points_stood_for(ends, nearest) == std::vector<std::size_t>{3, 0, 3});
}
