#include "engine/codec/direct_lattice.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>
#include <vector>

#include "engine/coding/lattice_point_coder.hpp"
#include "engine/geometry/morton.hpp"

namespace sspc::engine {

double direct_step_for(double max_error) {
  constexpr double kRoundingMargin = 1 - 1e-9;
  return 2 * max_error / std::sqrt(3.0) * kRoundingMargin;
}

DirectLattice::DirectLattice(const TileHeader& header, double step) : header_(header), step_(step) {}

DirectCell DirectLattice::cell_of(const double* p) const {
  DirectCell c{};
  for (int a = 0; a < 3; ++a) {
    const double k = std::floor((p[a] - header_.origin[a]) / step_);
    c[a] = static_cast<std::uint64_t>(std::clamp(k, 0.0, static_cast<double>(kMaxDirectCell)));
  }
  return c;
}

void DirectLattice::position(const DirectCell& cell, double* out) const {
  double centre[3];
  for (int a = 0; a < 3; ++a) centre[a] = header_.origin[a] + (static_cast<double>(cell[a]) + 0.5) * step_;
  clamp_to_region(header_, centre, out);
}

void clamp_to_region(const TileHeader& header, const double* p, double* out) {
  for (int a = 0; a < 3; ++a) {
    // Half-open region: the largest double below its max still belongs to it.
    const double top = header.region_max[a] > header.region_min[a]
                           ? std::nextafter(header.region_max[a], header.region_min[a])
                           : header.region_min[a];
    out[a] = std::clamp(p[a], header.region_min[a], top);
  }
}

DirectWindow window_of(std::span<const DirectCell> cells) {
  DirectWindow w;
  if (cells.empty()) return w;
  DirectCell hi{};
  w.offset.fill(kMaxDirectCell);
  for (const DirectCell& c : cells)
    for (int a = 0; a < 3; ++a) {
      w.offset[a] = std::min(w.offset[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  for (int a = 0; a < 3; ++a) w.depth = std::max(w.depth, static_cast<int>(std::bit_width(hi[a] - w.offset[a])));
  return w;
}

std::uint64_t window_code(const DirectCell& c, const DirectWindow& window) {
  return morton_encode(static_cast<std::uint32_t>(c[0] - window.offset[0]),
                       static_cast<std::uint32_t>(c[1] - window.offset[1]),
                       static_cast<std::uint32_t>(c[2] - window.offset[2]));
}

void canonical_order(std::vector<DirectCell>& cells, const DirectWindow& window) {
  // Each cell's code once, not twice a comparison: the sort was a tenth of
  // a LiDAR frame's encode, run on every split the sweeps try. Within a
  // window of at most kMortonBits levels equal codes are equal cells, so
  // the order and the duplicates dropped are the comparison sort's.
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) keyed[i] = {window_code(cells[i], window), i};
  std::sort(keyed.begin(), keyed.end());
  std::vector<DirectCell> sorted;
  sorted.reserve(cells.size());
  for (const auto& [code, i] : keyed)
    if (sorted.empty() || sorted.back() != cells[i]) sorted.push_back(cells[i]);
  cells = std::move(sorted);
}

void encode_window_cells(RangeEncoder& encoder, std::span<const DirectCell> cells, const DirectWindow& window) {
  std::vector<LatticeCell> local(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i)
    for (int a = 0; a < 3; ++a) local[i][a] = static_cast<std::uint32_t>(cells[i][a] - window.offset[a]);
  encode_lattice_points(encoder, local, window.depth);
}

std::vector<DirectCell> decode_window_cells(RangeDecoder& decoder, std::size_t count, const DirectWindow& window) {
  std::vector<DirectCell> cells;
  if (count == 0) return cells;
  const std::vector<LatticeCell> local = decode_lattice_points(decoder, count, window.depth);
  cells.resize(local.size());
  for (std::size_t i = 0; i < local.size(); ++i)
    for (int a = 0; a < 3; ++a) cells[i][a] = window.offset[a] + local[i][a];
  return cells;
}

}  // namespace sspc::engine
