#pragma once
// A patch's density level measures the points in its disc, but the decoder
// emits a patch's lattice only over the region it owns, and where the
// surface is not one sheet (vegetation, layers, a thick or noisy surface)
// patches of other orientations own the same points again: each emits them
// all. The encoder rebuilds the decoder's surface, so it can count what a
// patch emits against the input points it stands for (those whose nearest
// surface point is the patch's) and move its level to match.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace sspc::engine {

// The level at which a patch that emitted `emitted` points at `level` emits
// about `stands_for`: a patch's count goes as 1 / spacing², a level step is
// 2^(1/kDensitySteps) in spacing. A patch that stands for no point takes
// the coarsest level (its points are still the decoder's surface where no
// input lies); one that emitted none keeps its level.
std::int32_t balanced_density_level(std::int32_t level, std::size_t emitted, std::size_t stands_for);

// Per seed, how many input points it stands for: seed_ends[i] is one past
// the last surface point of seed i (the surface numbered seed after seed),
// nearest[p] the surface point nearest input point p or kNoSurfacePoint.
constexpr std::uint32_t kNoSurfacePoint = ~std::uint32_t{0};
std::vector<std::size_t> points_stood_for(std::span<const std::size_t> seed_ends,
                                          std::span<const std::uint32_t> nearest);

}  // namespace sspc::engine
