#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "streaming/tile_grid.hpp"
#include "tests/streaming/bucket_test_support.hpp"

namespace sspc::streaming {
namespace {

using test::require_error;
using test::Rng;

std::vector<std::size_t> brute_halo(const TileGrid& grid, double x, double y, double halo) {
  std::vector<std::size_t> out;
  for (std::size_t t = 0; t < grid.tile_count(); ++t)
    if (!test::owns(grid, t, x, y) && test::in_grown_box(grid, t, x, y, halo)) out.push_back(t);
  return out;
}

TEST_CASE("tile grid: tile count follows the target", "[streaming][grid]") {
  const TileGrid square = TileGrid::covering({0, 0, 0}, {1, 1, 1}, 100000, 10000);
  CHECK(square.columns() == 3);  // 9 square tiles is the nearest to 10
  CHECK(square.rows() == 3);
  CHECK(square.tile_size() == Approx(1.0 / 3));

  const TileGrid wide = TileGrid::covering({-5, 2, 0}, {15, 7, 3}, 1000000, 12500);  // 80 wanted
  const double count = static_cast<double>(wide.tile_count());
  CHECK(count >= 70);
  CHECK(count <= 90);

  CHECK(TileGrid::covering({0, 0, 0}, {1, 1, 1}, 5, 10000).tile_count() == 1);
  CHECK(TileGrid::covering({0, 0, 0}, {1, 1, 1}, 0, 10).tile_count() == 1);
}

TEST_CASE("tile grid: degenerate extents", "[streaming][grid]") {
  const TileGrid point = TileGrid::covering({3, 4, 5}, {3, 4, 5}, 1000, 10);
  CHECK(point.tile_count() == 1);
  CHECK(point.tile_of(3, 4) == 0);

  const TileGrid line = TileGrid::covering({0, 2, 0}, {10, 2, 0}, 1000, 100);
  CHECK(line.rows() == 1);
  CHECK(line.columns() == 10);
  CHECK(line.tile_of(10, 2) == 9);
  CHECK(line.tile_of(0, 2) == 0);
}

TEST_CASE("tile grid: the grid covers the box and cells are half-open", "[streaming][grid]") {
  const std::array<double, 3> lo{0.1, -0.3, 0}, hi{1.7, 0.9, 2};
  const TileGrid grid = TileGrid::covering(lo, hi, 77777, 1000);
  const TileBox first = grid.box(0);
  const TileBox last = grid.box(grid.tile_count() - 1);
  CHECK(first.min[0] == lo[0]);
  CHECK(first.min[1] == lo[1]);
  CHECK(last.max[0] >= hi[0]);
  CHECK(last.max[1] >= hi[1]);
  CHECK(first.min[2] == lo[2]);
  CHECK(last.max[2] == hi[2]);

  // A point on an inner edge belongs to the tile above it.
  const TileBox b = grid.box(grid.index(1, 1));
  CHECK(grid.tile_of(b.min[0], b.min[1]) == grid.index(1, 1));
  CHECK(grid.tile_of(b.max[0], b.max[1]) == grid.index(2, 2));
  CHECK(grid.tile_of(std::nextafter(b.min[0], -1.0), b.min[1]) == grid.index(0, 1));
  // The bbox maximum lands in the last tile.
  CHECK(grid.tile_of(hi[0], hi[1]) == grid.tile_count() - 1);

  Rng rng(7);
  for (int i = 0; i < 20000; ++i) {
    double x = rng.uniform(lo[0], hi[0]), y = rng.uniform(lo[1], hi[1]);
    if (i % 4 == 0) x = grid.box(grid.index(rng.next() % grid.columns(), 0)).min[0];
    if (i % 5 == 0) y = grid.box(grid.index(0, rng.next() % grid.rows())).min[1];
    const std::size_t t = grid.tile_of(x, y);
    REQUIRE(test::owns(grid, t, x, y));
    std::size_t owners = 0;
    for (std::size_t u = 0; u < grid.tile_count(); ++u) owners += test::owns(grid, u, x, y);
    REQUIRE(owners == 1);
  }
}

TEST_CASE("tile grid: halo tiles match brute force", "[streaming][grid]") {
  const TileGrid grid = TileGrid::covering({0, 0, 0}, {3, 2, 1}, 24000, 1000);
  Rng rng(11);
  std::vector<std::size_t> got;
  for (double halo : {0.0, 0.01, 0.1, grid.tile_size() * 0.5, grid.tile_size() * 1.7}) {
    for (int i = 0; i < 3000; ++i) {
      double x = rng.uniform(0, 3), y = rng.uniform(0, 2);
      // Exactly on a grown edge, where a closed test and an open one differ.
      if (i % 3 == 0) x = grid.box(grid.index(rng.next() % grid.columns(), 0)).max[0] + halo;
      if (i % 7 == 0) y = grid.box(grid.index(0, rng.next() % grid.rows())).min[1] - halo;
      if (x > 3 || y < 0) continue;
      grid.halo_tiles(x, y, halo, got);
      REQUIRE(got == brute_halo(grid, x, y, halo));
    }
  }
  // Zero halo still reaches the tile whose closed upper edge a point sits on.
  const TileBox b = grid.box(grid.index(0, 0));
  grid.halo_tiles(b.max[0], 0.5 * b.max[1], 0.0, got);
  CHECK(got == std::vector<std::size_t>{grid.index(0, 0)});
}

TEST_CASE("tile grid: invalid arguments and limits", "[streaming][grid]") {
  require_error([] { TileGrid::covering({0, 0, 0}, {1, 1, 1}, 10, 0); }, ErrorCode::InvalidArgument);
  require_error([] { TileGrid::covering({0, 0, 0}, {1, 1, 1}, std::uint64_t{1} << 40, 1); },
                ErrorCode::LimitExceeded, "limit");
  require_error([] { TileGrid({0, 0, 0}, 0.0, 1, 1, 0); }, ErrorCode::InvalidArgument);
  require_error([] { TileGrid({0, 0, 0}, 1.0, 0, 1, 0); }, ErrorCode::InvalidArgument);
  require_error([] { TileGrid({0, 0, 0}, 1.0, 2048, 2048, 0); }, ErrorCode::InvalidArgument);
}

}  // namespace
}  // namespace sspc::streaming
