// The crowded-seed check against brute force over every pair, on random
// cells at several densities and separations.
#include <catch2/catch.hpp>

#include <limits>
#include <optional>
#include <span>

#include <optional>
#include <vector>

#include "engine/codec/seed_separation.hpp"
#include "tests/codec/codec_test_support.hpp"

using sspc::engine::find_crowded_seed;
using sspc::engine::min_seed_separation_cells;
using sspc::engine::SeedRecord;

namespace {

// The first record with an earlier one closer than min_cells.
std::optional<std::size_t> brute_force(const std::vector<SeedRecord>& records, double min_cells) {
  for (std::size_t i = 0; i < records.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      double sq = 0;
      for (int a = 0; a < 3; ++a) {
        const double d = double(records[i].cell[a]) - records[j].cell[a];
        sq += d * d;
      }
      if (sq < min_cells * min_cells) return i;
    }
  return std::nullopt;
}

SeedRecord at(std::int32_t x, std::int32_t y, std::int32_t z) {
  SeedRecord r;
  r.cell = {x, y, z};
  return r;
}

std::vector<SeedRecord> records_at(std::size_t n, std::int32_t extent, sspc::test::CloudRng& rng) {
  std::vector<SeedRecord> records(n);
  for (auto& r : records)
    for (auto& c : r.cell) c = static_cast<std::int32_t>(rng.below(static_cast<std::uint32_t>(extent)));
  return records;
}

}  // namespace

TEST_CASE("the crowded seed found is the one brute force finds", "[codec][seed_separation]") {
  sspc::test::CloudRng rng(91);
  for (double min_cells : {1.5, 3.0, 6.0, 6.5, 14.0})
    for (std::int32_t extent : {40, 200, 1000})
      for (int trial = 0; trial < 20; ++trial) {
        const auto records = records_at(60, extent, rng);
        INFO("min " << min_cells << " extent " << extent << " trial " << trial);
        CHECK(find_crowded_seed(records, min_cells) == brute_force(records, min_cells));
      }
}

TEST_CASE("seeds on a lattice one radius apart pass, one cell closer fails", "[codec][seed_separation]") {
  const double min_cells = min_seed_separation_cells(1.0, 1.0 / 8);
  CHECK(min_cells == 6.0);
  std::vector<SeedRecord> records;
  for (std::int32_t z = 0; z < 5; ++z)
    for (std::int32_t y = 0; y < 5; ++y)
      for (std::int32_t x = 0; x < 5; ++x) records.push_back(at(8 * x, 8 * y, 8 * z));
  CHECK_FALSE(find_crowded_seed(records, min_cells));
  records.push_back(at(8 * 2 + 5, 8 * 2, 8 * 2));
  CHECK(find_crowded_seed(records, min_cells) == records.size() - 1);
}

TEST_CASE("a separation of one cell or less accepts any distinct cells", "[codec][seed_separation]") {
  sspc::test::CloudRng rng(92);
  const auto records = records_at(500, 8, rng);  // many duplicates even
  CHECK_FALSE(find_crowded_seed(records, min_seed_separation_cells(1.0, 1.0)));
}

TEST_CASE("a separation wider than any two cells can lie apart makes every later seed crowded",
          "[codec][seeds]") {
  std::vector<sspc::engine::SeedRecord> records(3);
  records[0].cell = {-2147483647, -2147483647, -2147483647};
  records[1].cell = {2147483647, 2147483647, 2147483647};
  records[2].cell = {0, 0, 0};
  for (const double min_cells : {1e12, std::numeric_limits<double>::infinity()}) {
    INFO(min_cells);
    CHECK(sspc::engine::find_crowded_seed(records, min_cells) == std::optional<std::size_t>(1));
    CHECK_FALSE(sspc::engine::find_crowded_seed(std::span(records).first(1), min_cells).has_value());
  }
}
