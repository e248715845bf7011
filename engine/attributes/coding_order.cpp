#include "engine/attributes/coding_order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/geometry/morton.hpp"
#include "error/error.hpp"

namespace sspc::engine {
namespace {

struct LatticePoint {
  std::uint32_t cell[3];
};

// The lattice cell of each point: (x - min) scaled so the largest side spans
// 2^21 - 1 cells, rounded down, clamped (NaN to 0).
std::vector<LatticePoint> lattice_points(std::span<const double> xyz) {
  const std::size_t n = xyz.size() / 3;
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::numeric_limits<double>::infinity();
    hi[a] = -std::numeric_limits<double>::infinity();
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double v = xyz[3 * i + a];
      if (!std::isfinite(v)) continue;
      lo[a] = std::min(lo[a], v);
      hi[a] = std::max(hi[a], v);
    }
  }
  double side = 0;
  for (int a = 0; a < 3; ++a) {
    if (hi[a] >= lo[a]) side = std::max(side, hi[a] - lo[a]);
  }
  const double max_cell = static_cast<double>(kMortonMaxCell);
  const double scale = side > 0 && std::isfinite(side) ? max_cell / side : 0.0;
  std::vector<LatticePoint> cells(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double c = std::floor((xyz[3 * i + a] - lo[a]) * scale);
      // Written so that NaN fails the first test.
      cells[i].cell[a] = c >= 0 ? static_cast<std::uint32_t>(std::min(c, max_cell)) : 0u;
    }
  }
  return cells;
}

std::uint64_t squared_distance(const LatticePoint& p, const LatticePoint& q) {
  std::uint64_t sum = 0;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t d = static_cast<std::int64_t>(p.cell[a]) - static_cast<std::int64_t>(q.cell[a]);
    sum += static_cast<std::uint64_t>(d * d);
  }
  return sum;
}

// The predictors of points [begin, end) in coding order: up to
// kMaxNeighbours of the kWindow points before each.
void search_predictors(const std::vector<LatticePoint>& ordered, std::size_t begin, std::size_t end,
                       Predictor* predictors, std::uint8_t* counts) {
  constexpr std::size_t kMaxNeighbours = CodingOrder::kMaxNeighbours;
  constexpr std::size_t kWindow = CodingOrder::kWindow;
  for (std::size_t i = begin > 1 ? begin : 1; i < end; ++i) {
    Predictor* best = &predictors[kMaxNeighbours * i];
    std::size_t count = 0;
    const std::size_t first = i > kWindow ? i - kWindow : 0;
    // Most recent first; a later candidate replaces a kept one only when
    // strictly nearer, so equal distances keep the most recent.
    for (std::size_t j = i; j-- > first;) {
      const std::uint64_t d = squared_distance(ordered[i], ordered[j]);
      if (count == kMaxNeighbours && d >= best[count - 1].squared_distance) continue;
      std::size_t k = count < kMaxNeighbours ? count++ : count - 1;
      while (k > 0 && best[k - 1].squared_distance > d) {
        best[k] = best[k - 1];
        --k;
      }
      best[k] = {static_cast<std::uint32_t>(j), d};
    }
    counts[i] = static_cast<std::uint8_t>(count);
  }
}

}  // namespace

CodingOrder::CodingOrder(std::span<const double> xyz, const PieceRunner& run) {
  if (xyz.size() % 3 != 0 || xyz.size() / 3 >= std::numeric_limits<std::uint32_t>::max()) {
    throw Error(ErrorCode::InvalidArgument,
                "attribute coding order: " + std::to_string(xyz.size()) + " coordinates");
  }
  const std::size_t n = xyz.size() / 3;
  const std::vector<LatticePoint> cells = lattice_points(xyz);
  {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
    for (std::size_t i = 0; i < n; ++i) {
      const LatticePoint& c = cells[i];
      keyed[i] = {morton_encode(c.cell[0], c.cell[1], c.cell[2]), static_cast<std::uint32_t>(i)};
    }
    std::sort(keyed.begin(), keyed.end());
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) order_[i] = keyed[i].second;
  }
  // The lattice points in coding order, for a compact window scan.
  std::vector<LatticePoint> ordered(n);
  for (std::size_t i = 0; i < n; ++i) ordered[i] = cells[order_[i]];

  predictor_count_.assign(n, 0);
  predictors_.assign(kMaxNeighbours * n, Predictor{});
  // Each point's search reads the ordered points only: pieces are independent.
  constexpr std::size_t kPiecePoints = 16384;
  const ItemPieces pieces{n, kPiecePoints};
  run_pieces(run, pieces.count(), [&](std::size_t p) {
    search_predictors(ordered, pieces.begin(p), pieces.end(p), predictors_.data(), predictor_count_.data());
  });
}

CodingOrder CodingOrder::in_sequence(std::size_t n) {
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::InvalidArgument, "attribute coding order: " + std::to_string(n) + " points");
  CodingOrder c;
  c.order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) c.order_[i] = static_cast<std::uint32_t>(i);
  c.predictor_count_.assign(n, 0);
  c.predictors_.assign(kMaxNeighbours * n, Predictor{});
  for (std::size_t i = 1; i < n; ++i) {
    const std::size_t count = std::min(i, kMaxNeighbours);
    for (std::size_t k = 0; k < count; ++k)
      c.predictors_[kMaxNeighbours * i + k] = {static_cast<std::uint32_t>(i - 1 - k), (k + 1) * (k + 1)};
    c.predictor_count_[i] = static_cast<std::uint8_t>(count);
  }
  return c;
}

}  // namespace sspc::engine
