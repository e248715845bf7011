// Direct points at a coarser spacing: one per occupied lattice cell, the
// one nearest the cell's centre, in decoded order, cells anchored at the
// origin whatever the points before `first`.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <tuple>
#include <vector>

#include "engine/codec/lattice_thinning.hpp"
#include "tests/codec/codec_test_support.hpp"

using sspc::engine::thin_in_order;
using sspc::engine::thin_on_lattice;

TEST_CASE("thinning keeps the point nearest each cell's centre, in order", "[codec][thinning]") {
  // Cells of step 2: [0,2)³ holds three points, [2,4)×[0,2)² one, and
  // [-2,0)×[0,2)² two.
  std::vector<double> xyz = {
      0.1, 0.1, 0.1,   // cell (0,0,0), far from its centre (1,1,1)
      2.5, 1.0, 1.0,   // cell (1,0,0), alone
      0.9, 1.2, 1.1,   // cell (0,0,0), nearest its centre
      -1.0, 1.0, 1.0,  // cell (-1,0,0), at its centre
      1.9, 1.9, 1.9,   // cell (0,0,0)
      -0.1, 0.5, 0.5,  // cell (-1,0,0)
  };
  thin_on_lattice(xyz, 0, 2.0);
  const std::vector<double> want = {2.5, 1.0, 1.0, 0.9, 1.2, 1.1, -1.0, 1.0, 1.0};
  CHECK(xyz == want);
}

TEST_CASE("thinning leaves the points before `first` alone", "[codec][thinning]") {
  std::vector<double> xyz = {0.1, 0.1, 0.1, 0.2, 0.2, 0.2, 0.3, 0.3, 0.3, 0.4, 0.4, 0.4};
  thin_on_lattice(xyz, 2, 1.0);
  const std::vector<double> want = {0.1, 0.1, 0.1, 0.2, 0.2, 0.2, 0.4, 0.4, 0.4};
  CHECK(xyz == want);
}

TEST_CASE("thinning a dense random cloud leaves one point per occupied cell", "[codec][thinning]") {
  sspc::test::CloudRng rng(7);
  std::vector<double> xyz;
  std::set<std::tuple<long, long, long>> cells;
  const double step = 0.75;
  for (int i = 0; i < 5000; ++i) {
    const double p[3] = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(100, 102)};
    xyz.insert(xyz.end(), p, p + 3);
    cells.insert({std::lround(std::floor(p[0] / step)), std::lround(std::floor(p[1] / step)),
                  std::lround(std::floor(p[2] / step))});
  }
  std::vector<double> thinned = xyz;
  thin_on_lattice(thinned, 0, step);
  REQUIRE(thinned.size() == 3 * cells.size());
  std::set<std::tuple<long, long, long>> seen;
  for (std::size_t p = 0; p < thinned.size(); p += 3)
    seen.insert({std::lround(std::floor(thinned[p] / step)), std::lround(std::floor(thinned[p + 1] / step)),
                 std::lround(std::floor(thinned[p + 2] / step))});
  CHECK(seen == cells);
  // A step finer than any gap keeps every point.
  std::vector<double> fine = xyz;
  thin_on_lattice(fine, 0, 1e-9);
  CHECK(fine == xyz);
}

TEST_CASE("thinning points whose cells are too far apart to pack", "[codec][thinning]") {
  // 5,000,000 cells apart on x: more than a packed key's 2^21.
  std::vector<double> xyz = {0.0001, 0, 0, 5000.0002, 0, 0, 0.0004, 0, 0, 5000.0009, 0, 0};
  thin_on_lattice(xyz, 0, 0.001);
  const std::vector<double> want = {5000.0002, 0, 0, 0.0004, 0, 0};
  CHECK(xyz == want);
}

TEST_CASE("thinning in order keeps an even share of any run, after `first`", "[codec][thinning]") {
  std::vector<double> xyz;
  for (int i = 0; i < 1000; ++i) xyz.insert(xyz.end(), {double(i), 0.0, 0.0});
  std::vector<double> quarter = xyz;
  thin_in_order(quarter, 10, 0.25);
  // The ten points before `first` stay; of the 990 after, 990 / 4 to within one.
  REQUIRE(quarter.size() % 3 == 0);
  const std::size_t kept = quarter.size() / 3 - 10;
  CHECK(kept >= 247);
  CHECK(kept <= 248);
  for (int i = 0; i < 10; ++i) CHECK(quarter[3 * i] == i);
  // Evenly: the kept points are four apart, in their order.
  for (std::size_t k = 11; k < quarter.size() / 3; ++k) CHECK(quarter[3 * k] - quarter[3 * (k - 1)] == 4);
  // A share of one or more keeps all, none keeps none after `first`.
  std::vector<double> all = xyz;
  thin_in_order(all, 0, 1.5);
  CHECK(all == xyz);
  std::vector<double> none = xyz;
  thin_in_order(none, 3, 0);
  CHECK(none.size() == 9);
  // Any share: within one of n · share.
  for (const double share : {0.1, 1.0 / 16, 0.37, 0.9}) {
    std::vector<double> t = xyz;
    thin_in_order(t, 0, share);
    INFO(share);
    CHECK(std::abs(static_cast<double>(t.size() / 3) - 1000 * share) <= 1);
  }
}
