#pragma once
// Everything the tile payload stores per seed; encoder and decoder fill and
// read these in the same (Morton) order.
#include <cstdint>
#include <vector>

#include "engine/codec/patch_extractor.hpp"
#include "engine/geometry/patch_support.hpp"

namespace sspc::engine {

// Sparse coefficients after scalar quantization: atoms ascending.
struct QuantizedCode {
  std::vector<std::uint16_t> atoms;
  std::vector<std::int32_t> levels;
};

struct SeedRecord {
  SeedCell cell{};
  FrameCode frame;
  PatchSupport support;
  QuantizedCode code;
  // Output sampling: lattice spacing = R * 2^(density_level / kDensitySteps);
  // no points at all when empty.
  bool empty = false;
  std::int32_t density_level = 0;
};

constexpr int kDensitySteps = 8;  // levels per octave of spacing
// Spacing between R/256 and 4R: finer would mean over 2e5 points per patch.
constexpr std::int32_t kMinDensityLevel = -8 * 8;
constexpr std::int32_t kMaxDensityLevel = 8 * 2;

}  // namespace sspc::engine
