#include "engine/codec/direct_fill.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

#include "engine/codec/direct_lattice.hpp"
#include "engine/geometry/point_hash_grid.hpp"

namespace sspc::engine {

namespace {
// Cells of a line, a ring or a surface touch their neighbours (at most
// √3 steps apart), and a sweep codes the next point just past the direct
// error (√3/2 steps) of the last: two steps find them either way.
constexpr double kNeighbourReach = 2;
constexpr std::size_t kNeighbours = 6;
// A quarter of the way stays inside the cell of a lattice point. Measured
// on the airborne and street scans, where most points are coded directly:
// an eighth and a sixteenth kept the added points farther from the input.
constexpr double kFirstShare = 0.25;
// How many coded neighbours a point's share of the added points follows,
// at most: the cells of a dense part have more of them about, and held
// more points (measured as above: nearer the input than an even share).
constexpr std::size_t kMostCounted = 26;
// Points a piece of the neighbour visits holds: fixed, so the pieces are
// the data's alone.
constexpr std::size_t kPiecePoints = 4096;

}  // namespace

void fill_direct_points(std::span<const double> coded, std::size_t filled, double step, const TileHeader& header,
                        std::vector<double>& out, const PieceRunner& run) {
  const std::size_t n = coded.size() / 3;
  if (n == 0 || filled == 0 || !(step > 0)) return;
  const double reach = kNeighbourReach * step;
  const PointHashGrid grid(coded, reach, run);
  // Each point takes a share of the added points by the coded neighbours
  // within reach of it; one with none gives no direction to follow, and
  // takes none while any other has some. Its neighbours (the nearest that
  // are not copies of it) come from the same visit, for the points below.
  // Each point's answer is its own, so the visits run in pieces.
  std::vector<std::size_t> weight(n);
  std::vector<std::uint32_t> neighbours(kNeighbours * n);
  std::vector<std::uint8_t> neighbour_count(n);
  const ItemPieces pieces{n, kPiecePoints};
  run_pieces(run, pieces.count(), [&](std::size_t p) {
    std::vector<Neighbour> near;
    for (std::size_t i = pieces.begin(p); i < pieces.end(p); ++i) {
      // Of the kMostCounted + 1 nearest within reach (the point itself and
      // its copies first, at distance 0), those that are not copies.
      const PointHashGrid::WithinCount c = grid.nearest_counted(&coded[3 * i], reach, kNeighbours + 1, near);
      weight[i] = std::min(c.within, kMostCounted + 1) - std::min(c.coincident, kMostCounted + 1);
      std::size_t k = 0;
      for (const Neighbour& q : near)
        if (q.squared_distance != 0 && k < kNeighbours) neighbours[kNeighbours * i + k++] = q.index;
      neighbour_count[i] = static_cast<std::uint8_t>(k);
    }
  });
  std::size_t total = 0;
  for (const std::size_t w : weight) total += w;
  if (total == 0) {
    std::fill(weight.begin(), weight.end(), 1);
    total = n;
  }
  out.reserve(out.size() + 3 * filled);
  std::size_t before = 0;  // weight of the points before i
  std::vector<std::array<double, 3>> toward;  // a point's neighbours, as offsets from it
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t extra = (before + weight[i]) * filled / total - before * filled / total;
    before += weight[i];
    if (extra == 0) continue;
    const double* p = &coded[3 * i];
    toward.clear();
    for (std::size_t k = kNeighbours * i; k < kNeighbours * i + neighbour_count[i]; ++k) {
      const double* o = &coded[3 * std::size_t{neighbours[k]}];
      toward.push_back({o[0] - p[0], o[1] - p[1], o[2] - p[2]});
    }
    // The added points start from the centroid of the point and its
    // neighbours: nearer the input's structure than any one of them.
    double centre[3] = {p[0], p[1], p[2]};
    for (const auto& d : toward)
      for (int a = 0; a < 3; ++a) centre[a] += d[a] / static_cast<double>(toward.size() + 1);
    for (auto& d : toward)
      for (int a = 0; a < 3; ++a) d[a] += p[a] - centre[a];
    const std::size_t ways = toward.empty() ? 6 : toward.size();
    for (std::size_t k = 0; k < extra; ++k) {
      const double share = kFirstShare / static_cast<double>(1 + k / ways);
      const std::size_t way = k % ways;
      double q[3] = {centre[0], centre[1], centre[2]};
      if (toward.empty())
        q[way / 2] += (way % 2 ? -share : share) * step;
      else
        for (int a = 0; a < 3; ++a) q[a] += share * toward[way][a];
      double clamped[3];
      clamp_to_region(header, q, clamped);
      out.insert(out.end(), {clamped[0], clamped[1], clamped[2]});
    }
  }
}

}  // namespace sspc::engine
