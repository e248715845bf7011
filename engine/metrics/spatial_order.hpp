#pragma once
// Morton (Z-order) permutation of a cloud. k-d tree queries issued in this
// order, against a tree built over points stored in this order, touch memory
// that is already cached: on unordered clouds this is several times faster,
// and every metric is invariant under the permutation.
#include <cstdint>
#include <span>
#include <vector>

namespace sspc::engine {

// Indices of the points of `xyz` (3*N finite doubles, N < 2^32) sorted by
// their 63-bit Morton code over the cloud's own bounding box; ties keep
// index order, so the permutation is fully deterministic.
std::vector<std::uint32_t> morton_order(std::span<const double> xyz);

// The triples of `values` (3 per point) listed in `order`.
std::vector<double> gather_triples(std::span<const double> values,
                                   const std::vector<std::uint32_t>& order);
std::vector<float> gather_triples(std::span<const float> values,
                                  const std::vector<std::uint32_t>& order);

}  // namespace sspc::engine
