// The `city` cloud: exact counts, determinism, independence from the block
// size, growth of the city with the count, and the surfaces a survey of
// streets and buildings must show, measured on the output itself.
#include "tools/synth/city_scan.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "tests/tools/synth_test_support.hpp"
#include "tools/synth/city_lot.hpp"
#include "tools/synth/city_sheets.hpp"

namespace {

using sspc::ErrorCode;
using sspc::tools::CityLot;
using sspc::tools::CityScanGenerator;
using sspc::tools::CityScanOptions;
using sspc::tools::test::drain;
using sspc::tools::test::require_error;

CityScanOptions city(std::uint64_t points, std::uint64_t seed = 1, double spacing = 0.04) {
  CityScanOptions options;
  options.points = points;
  options.seed = seed;
  options.spacing = spacing;
  return options;
}

std::vector<double> generate(const CityScanOptions& options, std::size_t block = 65536) {
  CityScanGenerator generator(options);
  return drain(generator, block);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (const double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double stddev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (const double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// Share of the lot's surface area in sheets of `kind`.
double area_share(const CityLot& lot, sspc::tools::CitySheetKind kind) {
  double part = 0, whole = 0;
  for (const auto& s : sspc::tools::lot_sheets(lot)) {
    whole += static_cast<double>(s.weight());
    if (s.kind == kind) part += static_cast<double>(s.weight());
  }
  return part / whole;
}

// Horizontal distance from (x, y) to the footprint's outline, lot-local.
double to_outline(const sspc::tools::LotRect& r, double x, double y) {
  const double dx = std::max({r.x0 - x, 0.0, x - r.x1}), dy = std::max({r.y0 - y, 0.0, y - r.y1});
  if (dx > 0 || dy > 0) return std::hypot(dx, dy);
  return std::min({x - r.x0, r.x1 - x, y - r.y0, r.y1 - y});
}

}  // namespace

TEST_CASE("city gives exactly the requested number of points", "[synth][city]") {
  for (const double spacing : {0.04, 0.5}) {
    for (const std::uint64_t n : {std::uint64_t{1}, std::uint64_t{1000}, std::uint64_t{123457}}) {
      INFO("points " << n << ", spacing " << spacing);
      CityScanGenerator generator(city(n, 3, spacing));
      const std::vector<double> xyz = drain(generator, 10000);
      CHECK(xyz.size() == 3 * n);
      CHECK(generator.emitted() == n);
      sspc::io::PointBlock block;
      CHECK(generator.next(block, 100) == 0);
      CHECK(block.size() == 0);
      CHECK(std::all_of(xyz.begin(), xyz.end(), [](double v) { return std::isfinite(v); }));
    }
  }
  // At the coarse spacing the 123457 points spread over several lots.
  CHECK(CityScanGenerator(city(123457, 3, 0.5)).scene().lot_count() == 16);
}

TEST_CASE("city is a function of the seed alone", "[synth][city]") {
  const std::vector<double> a = generate(city(30000, 7, 0.5));
  CHECK(a == generate(city(30000, 7, 0.5)));
  const std::vector<double> b = generate(city(30000, 8, 0.5));
  REQUIRE(b.size() == a.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != b[i];
  CHECK(differ > a.size() * 9 / 10);
}

TEST_CASE("city does not depend on the block size", "[synth][city]") {
  const std::vector<double> whole = generate(city(20000, 2, 0.5), 20000);
  for (const std::size_t block : {std::size_t{1}, std::size_t{7}, std::size_t{4096}}) {
    INFO("block " << block);
    CHECK(generate(city(20000, 2, 0.5), block) == whole);
  }
}

TEST_CASE("city area grows in proportion to the count", "[synth][city]") {
  // Area per point stays put from 10^8 to 10^10 points at the 4 cm default.
  const double reference = [] {
    const CityScanGenerator g(city(10'000'000'000ull));
    return g.extent().width() * g.extent().height() / 1e10;
  }();
  for (const std::uint64_t n : {100'000'000ull, 400'000'000ull, 1'000'000'000ull}) {
    INFO("points " << n);
    const CityScanGenerator g(city(n));
    CHECK(g.extent().width() == g.extent().height());
    const double per_point = g.extent().width() * g.extent().height() / static_cast<double>(n);
    CHECK(per_point / reference == Approx(1.0).margin(0.06));
    CHECK(g.spacing() == Approx(0.04).epsilon(0.3));
  }
  // Ten times the side for a hundred times the points.
  CHECK(CityScanGenerator(city(10'000'000'000ull)).extent().width() ==
        Approx(10.0 * CityScanGenerator(city(100'000'000ull)).extent().width()));
}

TEST_CASE("city points fill the extent it reports", "[synth][city]") {
  CityScanGenerator generator(city(200000, 5, 0.5));
  const sspc::tools::PlaneRect e = generator.extent();
  REQUIRE(generator.scene().lots_per_side() == 4);
  CHECK(e.width() == Approx(4 * sspc::tools::kLotPitch));
  CHECK(e.x_min == Approx(-e.x_max));
  const std::vector<double> xyz = drain(generator, 65536);
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], xyz[i]);
    hi[i % 3] = std::max(hi[i % 3], xyz[i]);
  }
  // Ground reaches the city's edges; only outliers stray past them.
  CHECK(lo[0] == Approx(e.x_min).margin(0.6));
  CHECK(hi[0] == Approx(e.x_max).margin(0.6));
  CHECK(lo[1] == Approx(e.y_min).margin(0.6));
  CHECK(hi[1] == Approx(e.y_max).margin(0.6));
  CHECK(lo[2] > -0.6);
  CHECK(hi[2] < 0.15 + 8 * sspc::tools::kFloorHeight + 0.6 + 1.5 + 0.6);
}

TEST_CASE("city has ground, kerbs, facades with windows, roofs and poles", "[synth][city]") {
  using sspc::tools::CitySheetKind;
  CityScanOptions options = city(300000, 11);
  options.outlier_share = 0;
  CityScanGenerator generator(options);
  REQUIRE(generator.scene().lot_count() == 1);
  const CityLot lot = generator.scene().lot(0);
  const std::vector<double> xyz = drain(generator, 65536);
  const double n = static_cast<double>(xyz.size() / 3);
  std::size_t facade = 0, roof = 0, roadway = 0, sidewalk = 0, pole = 0;
  std::vector<double> south_offsets, roadway_z;
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    const double x = xyz[i] - lot.origin_x, y = xyz[i + 1] - lot.origin_y, z = xyz[i + 2];
    const double outline = to_outline(lot.footprint, x, y);
    const bool inside = lot.footprint.contains(x, y);
    if (z > 1.5 && z < lot.height - 1.0 && (inside ? outline < 0.3 : outline < 1.1)) {
      ++facade;
      if (y < lot.footprint.y0 + 0.3 && x > lot.footprint.x0 + 1 && x < lot.footprint.x1 - 1)
        south_offsets.push_back(lot.footprint.y0 - y);  // outward positive
    }
    if (inside && outline > 0.5 && z > lot.height - 0.05) ++roof;
    const double kerb = std::min({x, y, sspc::tools::kLotPitch - x, sspc::tools::kLotPitch - y});
    if (kerb < sspc::tools::kKerbInset - 0.1 && std::abs(z) < 0.05) {
      ++roadway;
      roadway_z.push_back(z);
    }
    if (kerb > sspc::tools::kKerbInset + 0.1 && !inside && std::abs(z - 0.15) < 0.05) ++sidewalk;
    const double pole_y = sspc::tools::kKerbInset + 0.5;
    if (std::hypot(x - 8.0, y - pole_y) < 0.12 && z > 1.0 && z < 6.0) ++pole;
  }
  // Facade points, bar those of the bottom and top metre, are most of the
  // facades' share of the area.
  const double facade_share = area_share(lot, CitySheetKind::Facade);
  CHECK(facade_share > 0.25);
  CHECK(facade / n > 0.7 * facade_share);
  CHECK(facade / n < 1.05 * facade_share);
  CHECK(roof / n > 0.6 * area_share(lot, CitySheetKind::Roof));
  CHECK(roadway / n > 0.1);
  CHECK(sidewalk / n > 0.05);
  CHECK(pole > 50);
  // The wall is plain in most places, recessed in the windows.
  REQUIRE(south_offsets.size() > 1000);
  const auto share_near = [&](double offset) {
    return static_cast<double>(std::count_if(south_offsets.begin(), south_offsets.end(),
                                             [&](double d) { return std::abs(d - offset) < 0.02; })) /
           static_cast<double>(south_offsets.size());
  };
  CHECK(share_near(0.0) > 0.3);
  CHECK(share_near(-0.18) > 0.1);
  // Noise along the normal: the roadway is flat, so its z spread is sigma.
  CHECK(stddev(roadway_z) == Approx(generator.noise()).epsilon(0.05));
  CHECK(generator.noise() == Approx(0.004));
}

TEST_CASE("city without noise puts the roof exactly at roof level", "[synth][city]") {
  CityScanOptions options = city(50000, 4);
  options.noise = 0;
  options.outlier_share = 0;
  CityScanGenerator generator(options);
  const CityLot lot = generator.scene().lot(0);
  const std::vector<double> xyz = drain(generator, 65536);
  std::size_t exact = 0, above_ground = 0;
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    exact += xyz[i + 2] == lot.height;
    above_ground += xyz[i + 2] >= 0.0;
  }
  CHECK(exact > 1000);
  CHECK(above_ground == xyz.size() / 3);
}

TEST_CASE("city memory does not grow with the count", "[synth][city]") {
  CityScanGenerator small(city(1000, 1, 0.2));
  drain(small, 65536);
  CityScanGenerator large(city(2'000'000, 1, 0.2));
  REQUIRE(large.scene().lot_count() == 36);
  sspc::io::PointBlock block;
  std::uint64_t total = 0;
  std::size_t largest_block = 0;
  while (const std::size_t got = large.next(block, 65536)) {
    total += got;
    largest_block = std::max(largest_block, block.xyz.capacity());
  }
  CHECK(total == 2'000'000);
  CHECK(large.state_capacity() == small.state_capacity());
  CHECK(large.state_capacity() <= 2 * sspc::tools::kLotSheets);
  CHECK(largest_block <= 3 * 65536);
}

TEST_CASE("city rejects options out of range", "[synth][city][errors]") {
  require_error([] { CityScanGenerator g(city(0)); }, ErrorCode::InvalidArgument, "point count");
  require_error([] { CityScanGenerator g(city(20'000'000'000ull)); }, ErrorCode::InvalidArgument,
                "point count");
  require_error([] { CityScanGenerator g(city(10, 1, 0.001)); }, ErrorCode::InvalidArgument,
                "spacing");
  require_error([] { CityScanGenerator g(city(10, 1, 5.0)); }, ErrorCode::InvalidArgument,
                "spacing");
  CityScanOptions noisy = city(10);
  noisy.noise = std::numeric_limits<double>::quiet_NaN();
  require_error([&] { CityScanGenerator g(noisy); }, ErrorCode::InvalidArgument, "noise");
  CityScanOptions odd = city(10);
  odd.outlier_share = 0.7;
  require_error([&] { CityScanGenerator g(odd); }, ErrorCode::InvalidArgument, "outlier share");
  CityScanGenerator g(city(10));
  sspc::io::PointBlock block;
  require_error([&] { g.next(block, 0); }, ErrorCode::InvalidArgument, "block of 0");
}

TEST_CASE("city output is pinned bit for bit", "[synth][city]") {
  // Any change to the layout, sampling or randomness shows here; the scene
  // uses only exactly rounded arithmetic, so every machine gets this value.
  std::uint64_t hash = 0xCBF29CE484222325ull;  // FNV-1a over the doubles' bytes
  for (const double v : generate(city(5000, 1, 0.5))) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    for (int byte = 0; byte < 8; ++byte) {
      hash ^= (bits >> (8 * byte)) & 0xFF;
      hash *= 0x100000001B3ull;
    }
  }
  CHECK(hash == 0x3680AC348255651Cull);
}
