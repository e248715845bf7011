#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "engine/geometry/canonical_order.hpp"
#include "engine/geometry/morton.hpp"

namespace sspc::engine {
namespace {

// The points of `xyz` in `order`.
std::vector<double> in_order(const std::vector<double>& xyz, const std::vector<std::uint32_t>& order) {
  std::vector<double> out;
  for (std::uint32_t i : order) out.insert(out.end(), &xyz[3 * std::size_t{i}], &xyz[3 * std::size_t{i}] + 3);
  return out;
}

}  // namespace

TEST_CASE("canonical order: own points then halo, each the same for any order of its points", "[geometry][order]") {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-3, 5);
  std::vector<double> xyz;
  for (int i = 0; i < 5000; ++i) xyz.insert(xyz.end(), {u(rng), u(rng), 0.1 * u(rng)});
  const std::size_t own = 3200;
  const std::vector<std::uint32_t> order = canonical_order(xyz, own);
  // A permutation keeping the own points first.
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) REQUIRE(sorted[k] == k);
  CHECK(std::all_of(order.begin(), order.begin() + own, [&](std::uint32_t i) { return i < own; }));

  // Shuffled within own and within halo: the same points in the same order.
  std::vector<std::uint32_t> mix(5000);
  std::iota(mix.begin(), mix.end(), 0u);
  std::shuffle(mix.begin(), mix.begin() + own, rng);
  std::shuffle(mix.begin() + own, mix.end(), rng);
  const std::vector<double> other = in_order(xyz, mix);
  REQUIRE(other != xyz);
  CHECK(in_order(other, canonical_order(other, own)) == in_order(xyz, order));

  // Neighbours in the order are neighbours in space: a Z-order walk.
  double step = 0;
  const std::vector<double> walked = in_order(xyz, order);
  for (std::size_t k = 1; k < own; ++k) step += std::abs(walked[3 * k] - walked[3 * k - 3]);
  CHECK(step / static_cast<double>(own) < 1.0);  // a random order steps 8/3 on average
}

TEST_CASE("canonical order: copies of a position follow the caller's order of them", "[geometry][order]") {
  // Four points at one position and one apart; the tag tells the copies apart.
  const std::vector<double> xyz = {1, 1, 1, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  const std::vector<int> tag = {3, 9, 1, 2, 0};
  const auto by_tag = [&](std::uint32_t a, std::uint32_t b) { return tag[a] < tag[b]; };
  const std::vector<std::uint32_t> order = canonical_order(xyz, xyz.size() / 3, by_tag);
  CHECK(order == std::vector<std::uint32_t>{1, 4, 2, 3, 0});
  // Cells too fine to part two points: their coordinates decide.
  const std::vector<double> close = {0, 0, 1e-9, 0, 0, 0, 1, 1, 1};
  CHECK(canonical_order(close, 3) == std::vector<std::uint32_t>{1, 0, 2});
}

}  // namespace sspc::engine
