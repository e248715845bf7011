#pragma once
// What the surface measures (engine/geometry/surface_bending,
// engine/geometry/height_map_misfit) share: a measure taken at a fixed
// stride over a tile's points, in pieces fixed by the data alone, so the
// values are the same however the pieces run; a stride over each disc's
// points; and a quantile of the values.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/piece_runner.hpp"

namespace sspc::engine {

// measure(i, scratch) at `samples` points at a fixed stride over the first
// `candidates` (samples <= candidates), `piece` samples to a piece, each
// piece with a Scratch of its own; the values >= 0, in sample order (a
// negative one says the point had too few neighbours).
template <class Scratch, class Measure>
std::vector<double> measure_at_stride(std::size_t samples, std::size_t candidates, std::size_t piece,
                                      const PieceRunner& run, const Measure& measure) {
  const double stride = static_cast<double>(candidates) / static_cast<double>(samples);
  const ItemPieces pieces{samples, piece};
  std::vector<std::vector<double>> parts(pieces.count());
  run_pieces(run, pieces.count(), [&](std::size_t p) {
    Scratch scratch;
    for (std::size_t k = pieces.begin(p); k < pieces.end(p); ++k) {
      const double value = measure(static_cast<std::size_t>(static_cast<double>(k) * stride), scratch);
      if (value >= 0) parts[p].push_back(value);
    }
  });
  std::vector<double> all;
  for (const auto& part : parts) all.insert(all.end(), part.begin(), part.end());
  return all;
}

// At most `most` of the points `within` a disc, at a stride over their
// indices in order (sorted here): the whole disc, not its nearest points.
inline void keep_at_stride(std::vector<std::uint32_t>& within, std::size_t most, std::vector<std::uint32_t>& kept) {
  std::sort(within.begin(), within.end());
  const std::size_t n = std::min(within.size(), most);
  kept.resize(n);
  for (std::size_t j = 0; j < n; ++j) kept[j] = within[j * within.size() / n];
}

// The `quantile` (0 to 1) of `values`; 0 when there are none.
inline double quantile_of(std::vector<double> values, double quantile) {
  if (values.empty()) return 0;
  const double rank = std::clamp(quantile, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(rank + 0.5);
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

}  // namespace sspc::engine
