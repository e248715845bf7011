#include "engine/metrics/spatial_order.hpp"

#include "engine/geometry/morton.hpp"

#include <algorithm>
#include <utility>

namespace sspc::engine {

namespace {

constexpr double kMortonCells = double(kMortonMaxCell);

template <class T>
std::vector<T> gather(std::span<const T> values, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(3 * order.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::size_t c = 0; c < 3; ++c) out[3 * i + c] = values[3 * std::size_t{order[i]} + c];
  return out;
}

}  // namespace

std::vector<std::uint32_t> morton_order(std::span<const double> xyz) {
  const std::size_t n = xyz.size() / 3;
  if (n == 0) return {};
  double lo[3] = {xyz[0], xyz[1], xyz[2]};
  double hi[3] = {xyz[0], xyz[1], xyz[2]};
  for (std::size_t i = 1; i < n; ++i)
    for (std::size_t c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], xyz[3 * i + c]);
      hi[c] = std::max(hi[c], xyz[3 * i + c]);
    }
  // One scale for all axes keeps cells cubic; a flat or single-point cloud
  // gets one cell per axis it has no extent along.
  const double side = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double scale = side > 0 ? kMortonCells / side : 0.0;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t key = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      const double cell = std::min((xyz[3 * i + c] - lo[c]) * scale, kMortonCells);
      key |= morton_spread(static_cast<std::uint32_t>(cell)) << c;
    }
    keyed[i] = {key, static_cast<std::uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = keyed[i].second;
  return order;
}

std::vector<double> gather_triples(std::span<const double> values,
                                   const std::vector<std::uint32_t>& order) {
  return gather(values, order);
}

std::vector<float> gather_triples(std::span<const float> values,
                                  const std::vector<std::uint32_t>& order) {
  return gather(values, order);
}

}  // namespace sspc::engine
