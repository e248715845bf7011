// Records put into a new order where they lie give what a copy in that
// order gives, for every width, and an order that is not a permutation is
// refused rather than looping or reading past the array.
#include <catch2/catch.hpp>

#include <cstdint>
#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "error/error.hpp"
#include "io/order_in_place.hpp"
#include "io/point_block.hpp"

namespace {

using sspc::io::order_in_place;

std::vector<std::uint32_t> shuffled(std::size_t n, unsigned seed) {
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

template <class T>
std::vector<T> copied_in_order(const std::vector<T>& values, std::size_t width, const std::vector<std::uint32_t>& order) {
  std::vector<T> out;
  for (std::uint32_t from : order)
    for (std::size_t c = 0; c < width; ++c) out.push_back(values[from * width + c]);
  return out;
}

}  // namespace

TEST_CASE("order_in_place gives what a copy in the order gives", "[order_in_place]") {
  for (std::size_t width : {1u, 3u, 8u}) {
    for (std::size_t n : {0u, 1u, 2u, 7u, 1000u}) {
      std::vector<double> values(n * width);
      for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0.5 * static_cast<double>(i);
      const std::vector<std::uint32_t> order = shuffled(n, static_cast<unsigned>(n + width));
      const std::vector<double> expected = copied_in_order(values, width, order);
      order_in_place(std::span<double>(values), width, order);
      CHECK(values == expected);
    }
  }
}

TEST_CASE("order_by_component gives what a copy in the order gives", "[order_in_place]") {
  for (std::size_t width : {1u, 3u, 8u}) {
    for (std::size_t n : {0u, 1u, 2u, 7u, 1000u}) {
      std::vector<float> values(n * width);
      for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0.25f * static_cast<float>(i);
      const std::vector<std::uint32_t> order = shuffled(n, static_cast<unsigned>(3 * n + width));
      const std::vector<float> expected = copied_in_order(values, width, order);
      sspc::io::order_by_component(std::span<float>(values), width, order);
      CHECK(values == expected);
    }
  }
  std::vector<int> values{1, 2, 3, 4};
  CHECK_THROWS_AS(sspc::io::order_by_component(std::span<int>(values), 1, std::vector<std::uint32_t>{1, 2, 1, 3}),
                  sspc::Error);
  CHECK(values == std::vector<int>{1, 2, 3, 4});  // untouched
  CHECK_THROWS_AS(sspc::io::order_by_component(std::span<int>(values), 1, std::vector<std::uint32_t>{1, 7, 0, 2}),
                  sspc::Error);
}

TEST_CASE("order_in_place handles the identity, one swap and one long cycle", "[order_in_place]") {
  std::vector<int> values{10, 11, 12, 13, 14};
  order_in_place(std::span<int>(values), 1, std::vector<std::uint32_t>{0, 1, 2, 3, 4});
  CHECK(values == std::vector<int>{10, 11, 12, 13, 14});
  order_in_place(std::span<int>(values), 1, std::vector<std::uint32_t>{1, 0, 2, 3, 4});
  CHECK(values == std::vector<int>{11, 10, 12, 13, 14});
  order_in_place(std::span<int>(values), 1, std::vector<std::uint32_t>{1, 2, 3, 4, 0});
  CHECK(values == std::vector<int>{10, 12, 13, 14, 11});
}

TEST_CASE("order_in_place refuses orders that are not permutations", "[order_in_place]") {
  std::vector<int> values{1, 2, 3, 4};
  // A repeated index: the cycle from 0 meets an index already placed.
  CHECK_THROWS_AS(order_in_place(std::span<int>(values), 1, std::vector<std::uint32_t>{1, 2, 1, 3}), sspc::Error);
  // An index past the records.
  std::vector<int> more{1, 2, 3};
  CHECK_THROWS_AS(order_in_place(std::span<int>(more), 1, std::vector<std::uint32_t>{1, 7, 0}), sspc::Error);
  // A count that does not match the values.
  CHECK_THROWS_AS(order_in_place(std::span<int>(more), 2, std::vector<std::uint32_t>{0, 1}), sspc::Error);
}

TEST_CASE("PointBlock::reorder moves coordinates, normals and attributes together", "[order_in_place]") {
  sspc::io::PointBlock block;
  block.set_attribute_fields({sspc::io::make_attribute_field("intensity", sspc::io::ScalarType::U16)});
  for (int i = 0; i < 50; ++i) {
    block.xyz.insert(block.xyz.end(), {1.0 * i, 2.0 * i, 3.0 * i});
    block.normals.insert(block.normals.end(), {0.f, 0.f, static_cast<float>(i)});
  }
  block.attributes.resize(50);
  for (int i = 0; i < 50; ++i) block.attributes.set(0, static_cast<std::size_t>(i), 100.0 + i);
  const std::vector<std::uint32_t> order = shuffled(50, 3);
  block.reorder(order);
  for (std::size_t k = 0; k < 50; ++k) {
    const double was = order[k];
    CHECK(block.xyz[3 * k] == was);
    CHECK(block.xyz[3 * k + 2] == 3 * was);
    CHECK(block.normals[3 * k + 2] == static_cast<float>(was));
    CHECK(block.attributes.get(0, k) == 100.0 + was);
  }
}
