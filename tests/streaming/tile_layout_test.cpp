#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "streaming/tile_layout.hpp"
#include "tests/streaming/bucket_test_support.hpp"

namespace sspc::streaming {
namespace {

using test::require_error;
using test::Rng;

std::vector<std::uint64_t> count_cells(const CellGrid& cells, const io::PointBlock& cloud) {
  std::vector<std::uint64_t> counts(cells.cell_count(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) ++counts[cells.cell_of(cloud.xyz[3 * i], cloud.xyz[3 * i + 1])];
  return counts;
}

// Open ground over 100 x 100 and, at (30, 70), a spot of radius 0.5 holding
// as many points again, as around a spinning LiDAR's position.
io::PointBlock ground_with_dense_spot() {
  io::PointBlock cloud = test::make_cloud(60000, 100, 100, 21);
  test::add_dense_spot(cloud, 60000, 30, 70, 0.5, 22);
  return cloud;
}

TileLayout layout_of(const io::PointBlock& cloud, double halo, std::uint64_t target) {
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < cloud.xyz.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], cloud.xyz[i]);
    hi[i % 3] = std::max(hi[i % 3], cloud.xyz[i]);
  }
  const CellGrid cells(lo, hi, halo);
  return TileLayout::balanced(cells, count_cells(cells, cloud), target);
}

std::vector<std::size_t> brute_halo(const TileLayout& layout, double x, double y, double halo) {
  std::vector<std::size_t> out;
  for (std::size_t t = 0; t < layout.tile_count(); ++t)
    if (!test::owns(layout, t, x, y) && test::in_grown_box(layout, t, x, y, halo)) out.push_back(t);
  return out;
}

TEST_CASE("cell grid: fine cells, never narrower than the halo", "[streaming][layout]") {
  const CellGrid fine({0, 0, 0}, {100, 50, 3}, 0.01);
  CHECK(fine.columns() == CellGrid::kMaxCellsPerAxis);
  CHECK(fine.rows() == CellGrid::kMaxCellsPerAxis);
  CHECK(fine.edge(0, fine.columns()) == 100);
  CHECK(fine.edge(1, fine.rows()) == 50);

  const CellGrid coarse({0, 0, 0}, {100, 50, 3}, 0.7);
  CHECK(coarse.columns() == 143);  // ceil(100 / 0.7)
  CHECK(coarse.rows() == 72);
  for (std::size_t k = 0; k + 1 < coarse.columns(); ++k)
    REQUIRE(coarse.edge(0, k + 1) - coarse.edge(0, k) >= 0.7 * (1 - 1e-12));
  CHECK(coarse.edge(0, coarse.columns()) - coarse.edge(0, coarse.columns() - 1) > 0);

  const CellGrid wide_halo({0, 0, 0}, {1, 1, 1}, 5);
  CHECK(wide_halo.cell_count() == 1);
  const CellGrid point({3, 4, 5}, {3, 4, 5}, 0);
  CHECK(point.cell_count() == 1);
  CHECK(point.cell_of(3, 4) == 0);
  const CellGrid speck({0, 0, 0}, {0x1p-1070, 1, 0}, 0);
  CHECK(speck.columns() == 1);
  CHECK(speck.cell(0, 0x1p-1070) == 0);
  const CellGrid line({0, 2, 0}, {10, 2, 0}, 0);
  CHECK(line.rows() == 1);
  CHECK(line.cell(0, 10) == line.columns() - 1);

  // Half-open cells, the last one closed, outside values clamped.
  CHECK(coarse.cell(0, coarse.edge(0, 5)) == 5);
  CHECK(coarse.cell(0, std::nextafter(coarse.edge(0, 5), -1.0)) == 4);
  CHECK(coarse.cell(0, 100) == coarse.columns() - 1);
  CHECK(coarse.cell(0, 1e9) == coarse.columns() - 1);
  CHECK(coarse.cell(1, -1e9) == 0);

  require_error([] { CellGrid({0, 0, 0}, {1, 1, 1}, -1); }, ErrorCode::InvalidArgument, "halo");
  require_error([] { CellGrid({0, 0, 0}, {1, 1, 1}, std::nan("")); }, ErrorCode::InvalidArgument, "halo");
  require_error([] { CellGrid({0, 0, 0}, {-1, 1, 1}, 0); }, ErrorCode::InvalidArgument);
  require_error([] { CellGrid({0, 0, 0}, {1, std::numeric_limits<double>::infinity(), 1}, 0); }, ErrorCode::InvalidArgument);
}

TEST_CASE("tile layout: a dense spot is cut until every tile fits the target", "[streaming][layout]") {
  const io::PointBlock cloud = ground_with_dense_spot();
  constexpr std::uint64_t kTarget = 5000;
  const TileLayout layout = layout_of(cloud, 0.05, kTarget);
  std::vector<std::uint64_t> own(layout.tile_count(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) ++own[layout.tile_of(cloud.xyz[3 * i], cloud.xyz[3 * i + 1])];
  for (std::size_t t = 0; t < layout.tile_count(); ++t) {
    INFO("tile " << t << " holds " << own[t]);
    REQUIRE((own[t] <= kTarget || test::single_cell(layout.cell_rect(t))));
  }
  // The spot holds half the points in a 3e-5 of the area: a uniform grid of
  // 24 tiles would put 60000 in one of them; halving counts keeps the tile
  // count near the ideal instead of cutting the open ground as finely.
  CHECK(layout.tile_count() >= 120000 / kTarget);
  CHECK(layout.tile_count() <= 4 * 120000 / kTarget);
  // Depth first, lower half first: tile 0 holds the lowest cell.
  CHECK(layout.tile_of(0, 0) == 0);
}

TEST_CASE("tile layout: a single crowded cell may exceed the target", "[streaming][layout]") {
  io::PointBlock cloud = test::make_cloud(1000, 10, 10, 4);
  test::add_dense_spot(cloud, 5000, 5, 5, 1e-4, 5);
  const TileLayout layout = layout_of(cloud, 0.5, 100);
  const std::size_t crowded = layout.tile_of(5, 5);
  CHECK(test::single_cell(layout.cell_rect(crowded)));
}

TEST_CASE("tile layout: tiles partition the extent", "[streaming][layout]") {
  const io::PointBlock cloud = ground_with_dense_spot();
  const TileLayout layout = layout_of(cloud, 0.3, 4000);
  const TileBox all = layout.extent();
  double area = 0;
  for (std::size_t t = 0; t < layout.tile_count(); ++t) {
    const TileBox b = layout.box(t);
    area += (b.max[0] - b.min[0]) * (b.max[1] - b.min[1]);
    CHECK(b.min[2] == all.min[2]);
    CHECK(b.max[2] == all.max[2]);
  }
  CHECK(area == Approx((all.max[0] - all.min[0]) * (all.max[1] - all.min[1])));

  Rng rng(7);
  const auto some_edge = [&](int axis) {
    const TileBox b = layout.box(rng.next() % layout.tile_count());
    return rng.next() % 2 == 0 ? b.min[axis] : b.max[axis];
  };
  for (int i = 0; i < 5000; ++i) {
    double x = rng.uniform(all.min[0], all.max[0]), y = rng.uniform(all.min[1], all.max[1]);
    if (i % 4 == 0) x = some_edge(0);
    if (i % 5 == 0) y = some_edge(1);
    if (i % 50 == 0) x = all.max[0];
    std::size_t owners = 0;
    for (std::size_t t = 0; t < layout.tile_count(); ++t) owners += test::owns(layout, t, x, y);
    REQUIRE(owners == 1);
    REQUIRE(test::owns(layout, layout.tile_of(x, y), x, y));
  }
}

TEST_CASE("tile layout: halo tiles match brute force", "[streaming][layout]") {
  const io::PointBlock cloud = ground_with_dense_spot();
  const double cell_halo = 0.2;
  const TileLayout layout = layout_of(cloud, cell_halo, 3000);
  const TileBox all = layout.extent();
  Rng rng(11);
  std::vector<std::size_t> got;
  // Up to the cell width the layout was made for, and beyond it.
  for (double halo : {0.0, 0.01, cell_halo, 3.0}) {
    for (int i = 0; i < 3000; ++i) {
      double x = rng.uniform(all.min[0], all.max[0]), y = rng.uniform(all.min[1], all.max[1]);
      if (i % 3 == 0) x = 30 + rng.uniform(-1, 1);  // in the spot, among small tiles
      if (i % 4 == 0) y = 70 + rng.uniform(-1, 1);
      // Exactly on a grown edge, where a closed test and an open one differ.
      const TileBox b = layout.box(rng.next() % layout.tile_count());
      if (i % 5 == 0) x = b.max[0] + halo;
      if (i % 7 == 0) y = b.min[1] - halo;
      // Points lie in the extent: outside it, tile_of clamps and owns() does not.
      if (x < all.min[0] || x > all.max[0] || y < all.min[1] || y > all.max[1]) continue;
      layout.halo_tiles(x, y, halo, got);
      REQUIRE(got == brute_halo(layout, x, y, halo));
    }
  }
  // Zero halo still reaches the tile whose upper edge a point sits on.
  const TileBox b = layout.box(0);
  layout.halo_tiles(b.max[0], b.min[1], 0.0, got);
  CHECK(got == std::vector<std::size_t>{0});
}

TEST_CASE("tile layout: few points give one tile; bad arguments", "[streaming][layout]") {
  const CellGrid cells({0, 0, 0}, {1, 1, 1}, 0.1);
  std::vector<std::uint64_t> counts(cells.cell_count(), 0);
  counts[3] = 7;
  const TileLayout one = TileLayout::balanced(cells, counts, 7);
  REQUIRE(one.tile_count() == 1);
  CHECK(one.box(0).min == cells.min());
  CHECK(one.box(0).max == cells.max());
  CHECK(TileLayout::balanced(cells, counts, 6).tile_count() >= 2);
  require_error([&] { TileLayout::balanced(cells, counts, 0); }, ErrorCode::InvalidArgument, "target");
  counts.pop_back();
  require_error([&] { TileLayout::balanced(cells, counts, 5); }, ErrorCode::InvalidArgument, "cell counts");
}

}  // namespace
}  // namespace sspc::streaming
