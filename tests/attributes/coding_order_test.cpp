#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/attributes/coding_order.hpp"
#include "tests/attributes/attribute_test_support.hpp"

using sspc::engine::CodingOrder;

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
      if (k > 0) REQUIRE(preds[k - 1].squared_distance <= preds[k].squared_distance);
    }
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
      REQUIRE(pa[k].squared_distance == pb[k].squared_distance);
    }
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
