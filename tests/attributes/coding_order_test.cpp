#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/attributes/coding_order.hpp"
#include "engine/geometry/morton.hpp"
#include "tests/attributes/attribute_test_support.hpp"

using sspc::engine::CodingOrder;

namespace {

// The lattice of coding_order.hpp, written out again from its description:
// 2^21 - 1 cells along the largest side of the bounding box, rounded down.
std::vector<std::int64_t> lattice_cells(const std::vector<double>& xyz) {
  const std::size_t n = xyz.size() / 3;
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = INFINITY, hi[a] = -INFINITY;
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], xyz[3 * i + a]), hi[a] = std::max(hi[a], xyz[3 * i + a]);
  double side = 0;
  for (int a = 0; a < 3; ++a) side = std::max(side, hi[a] - lo[a]);
  const double cells = (1 << 21) - 1;
  std::vector<std::int64_t> out(xyz.size());
  for (std::size_t k = 0; k < xyz.size(); ++k)
    out[k] = static_cast<std::int64_t>(std::min(std::floor((xyz[k] - lo[k % 3]) * cells / side), cells));
  return out;
}

// Every point's predictors are, of the kWindow points before it in the
// order, the three nearest on the lattice, equal distances to the most
// recent, nearest first: checked against a plain scan of the window.
void check_predictors_against_scan(const std::vector<double>& xyz) {
  const CodingOrder order(xyz);
  const std::vector<std::int64_t> cell = lattice_cells(xyz);
  const auto distance = [&](std::size_t p, std::size_t q) {
    std::uint64_t d = 0;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t e = cell[3 * order.point(p) + a] - cell[3 * order.point(q) + a];
      d += static_cast<std::uint64_t>(e * e);
    }
    return d;
  };
  for (std::size_t p = 0; p < order.size(); ++p) {
    std::vector<std::pair<std::uint64_t, std::size_t>> window;  // distance, age
    for (std::size_t q = p > CodingOrder::kWindow ? p - CodingOrder::kWindow : 0; q < p; ++q)
      window.emplace_back(distance(p, q), p - q);
    std::sort(window.begin(), window.end());
    const auto preds = order.predictors(p);
    REQUIRE(preds.size() == std::min(window.size(), CodingOrder::kMaxNeighbours));
    // The weights of the predictors' distances, added nearest first.
    const sspc::engine::PredictorWeights& w = order.weights(p);
    double total = 0;
    for (std::size_t k = 0; k < preds.size(); ++k) {
      INFO("position " << p << ", predictor " << k);
      REQUIRE(preds[k].position == p - window[k].second);
      const double weight = sspc::engine::predictor_weight(window[k].first);
      if (k > 0) REQUIRE(w.inverse_distance[k - 1] == weight);
      total += weight;
    }
    for (std::size_t k = std::max<std::size_t>(preds.size(), 1); k < CodingOrder::kMaxNeighbours; ++k)
      REQUIRE(w.inverse_distance[k - 1] == 0);
    REQUIRE(w.total == total);
    REQUIRE(w.inverse_total == (preds.empty() ? 0.0 : 1.0 / total));
  }
}

}  // namespace

TEST_CASE("coding order is a permutation with earlier, nearest predictors", "[attributes][order]") {
  const auto cloud = sspc::test::generated_cloud(3000, 7);
  const CodingOrder order(cloud.xyz);
  REQUIRE(order.size() == cloud.size());
  std::vector<std::uint32_t> sorted(order.points().begin(), order.points().end());
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) REQUIRE(sorted[i] == i);
  CHECK(order.predictors(0).empty());
  for (std::size_t p = 1; p < order.size(); ++p) {
    const auto preds = order.predictors(p);
    REQUIRE(preds.size() == std::min<std::size_t>(p, CodingOrder::kMaxNeighbours));
    for (std::size_t k = 0; k < preds.size(); ++k) {
      REQUIRE(preds[k].position < p);
      REQUIRE(p - preds[k].position <= CodingOrder::kWindow);
    }
    // Nearest first: the second's weight is at least the third's (the
    // window's scan above checks each weight exactly).
    if (preds.size() == 3) REQUIRE(order.weights(p).inverse_distance[0] >= order.weights(p).inverse_distance[1]);
    // No point of the window outside the predictors is strictly nearer in
    // real space by more than the lattice's rounding allows.
    const double worst = std::sqrt(sspc::test::squared_distance(cloud.xyz, order.point(p), cloud.xyz,
                                                                order.point(preds.back().position)));
    for (std::size_t j = p > CodingOrder::kWindow ? p - CodingOrder::kWindow : 0; j < p; ++j) {
      if (std::any_of(preds.begin(), preds.end(), [&](const auto& k) { return k.position == j; })) continue;
      const double d = std::sqrt(sspc::test::squared_distance(cloud.xyz, order.point(p), cloud.xyz, order.point(j)));
      REQUIRE(d >= worst - 1e-4);
    }
  }
}

TEST_CASE("coding order depends only on the positions", "[attributes][order]") {
  const auto cloud = sspc::test::generated_cloud(2000, 8);
  const std::vector<double> copy = cloud.xyz;
  const CodingOrder a(cloud.xyz), b(copy);
  REQUIRE(a.size() == b.size());
  for (std::size_t p = 0; p < a.size(); ++p) {
    REQUIRE(a.point(p) == b.point(p));
    const auto pa = a.predictors(p), pb = b.predictors(p);
    REQUIRE(pa.size() == pb.size());
    for (std::size_t k = 0; k < pa.size(); ++k) {
      REQUIRE(pa[k].position == pb[k].position);
    }
    REQUIRE(a.weights(p).total == b.weights(p).total);
    REQUIRE(a.weights(p).inverse_distance[0] == b.weights(p).inverse_distance[0]);
    REQUIRE(a.weights(p).inverse_distance[1] == b.weights(p).inverse_distance[1]);
  }
}

TEST_CASE("coding order of degenerate clouds", "[attributes][order]") {
  CHECK(CodingOrder(std::vector<double>{}).size() == 0);
  const CodingOrder one(std::vector<double>{1, 2, 3});
  CHECK(one.size() == 1);
  CHECK(one.predictors(0).empty());
  // All points equal, and a NaN: still an order, predictors at distance 0.
  const CodingOrder same(std::vector<double>{1, 1, 1, 1, 1, 1, 1, 1, 1, NAN, 1, 1});
  CHECK(same.size() == 4);
  CHECK(same.predictors(3).size() == 3);
}

TEST_CASE("coding order predictors are the window's nearest on the lattice", "[attributes][order]") {
  SECTION("scattered points") { check_predictors_against_scan(sspc::test::generated_cloud(3000, 11).xyz); }
  SECTION("a regular grid with copies: many equal distances") {
    std::vector<double> xyz;
    for (int copy = 0; copy < 2; ++copy)
      for (int x = 0; x < 20; ++x)
        for (int y = 0; y < 20; ++y)
          for (int z = 0; z < 3; ++z) xyz.insert(xyz.end(), {x * 0.5, y * 0.5, z * 2.0});
    check_predictors_against_scan(xyz);
  }
  SECTION("far apart clusters, so windows span large distances") {
    const auto cloud = sspc::test::generated_cloud(1500, 12);
    std::vector<double> xyz = cloud.xyz;
    for (std::size_t i = 0; i < xyz.size(); i += 3) xyz[i] += (i / 3) % 2 == 0 ? 0 : 1e6;
    check_predictors_against_scan(xyz);
  }
}

TEST_CASE("coding order is the lattice's Morton order, equal codes by point index", "[attributes][order]") {
  // Scattered points, and copies on a coarse grid (many equal codes): the
  // order the radix sort gives is std::sort's of (code, index).
  std::vector<double> xyz = sspc::test::generated_cloud(4000, 21).xyz;
  for (int i = 0; i < 3000; ++i) xyz.insert(xyz.end(), {double(i % 7), double((i / 7) % 5), double(i % 3)});
  const CodingOrder order(xyz);
  // The cells as the order computes them, (x - min) times (2^21 - 1) / side:
  // lattice_cells() divides last, which may round a cell the other way.
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t k = 0; k < xyz.size(); ++k) lo[k % 3] = std::min(lo[k % 3], xyz[k]), hi[k % 3] = std::max(hi[k % 3], xyz[k]);
  const double side = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double scale = ((1 << 21) - 1) / side;
  std::vector<std::int64_t> cell(xyz.size());
  for (std::size_t k = 0; k < xyz.size(); ++k)
    cell[k] = static_cast<std::int64_t>(std::min(std::floor((xyz[k] - lo[k % 3]) * scale), (1 << 21) - 1.0));
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(xyz.size() / 3);
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    const auto c = [&](int a) { return static_cast<std::uint32_t>(cell[3 * i + a]); };
    keyed[i] = {sspc::engine::morton_encode(c(0), c(1), c(2)), static_cast<std::uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  REQUIRE(order.size() == keyed.size());
  for (std::size_t p = 0; p < keyed.size(); ++p) REQUIRE(order.point(p) == keyed[p].second);
}

TEST_CASE("coding order weights are the inverse squared distances of the predictors", "[attributes][order]") {
  // A spatial order's are checked against the window's scan above; points
  // in their own order lie at squared distances 1, 4 and 9 of theirs.
  const CodingOrder order = CodingOrder::in_sequence(50);
  CHECK(order.weights(0).total == 0);
  CHECK(order.weights(0).inverse_total == 0);
  for (std::size_t p = 1; p < order.size(); ++p) {
    const auto preds = order.predictors(p);
    const sspc::engine::PredictorWeights& w = order.weights(p);
    REQUIRE(preds.size() == std::min<std::size_t>(p, 3));
    double weight[3] = {0, 0, 0}, total = 0;
    for (std::size_t k = 0; k < preds.size(); ++k) total += weight[k] = 1.0 / static_cast<double>((k + 1) * (k + 1));
    REQUIRE(w.inverse_distance[0] == weight[1]);
    REQUIRE(w.inverse_distance[1] == weight[2]);
    REQUIRE(w.total == total);
    REQUIRE(w.inverse_total == 1.0 / total);
  }
}
