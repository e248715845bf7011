// Attributes of points in a scanner's order: the sequence coding order,
// and continuous scheme 4, whose move-to-front table of residuals turns the
// recurring gaps of GPS time into ranks.
#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <vector>

#include "engine/attributes/attribute_coder.hpp"
#include "engine/attributes/coding_order.hpp"
#include "error/error.hpp"
#include "tests/error_test_support.hpp"

using sspc::engine::AttributeCoding;
using sspc::engine::AttributeKind;
using sspc::engine::AttributeScheme;
using sspc::engine::CodingOrder;

namespace {

// GPS time of a scanner firing at two alternating pulse periods, with
// multiple returns (equal times) and a jump at each scan line, exactly
// representable on the step 2^-35 of its binade.
std::vector<double> pulse_times(std::size_t n) {
  std::mt19937 rng(9);
  std::vector<double> t;
  std::int64_t ticks = std::int64_t{245000} << 35;
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 400 == 0) ticks += 600000000;  // the next scan line
    else if (rng() % 7 != 0) ticks += (i % 2 == 0) ? 347788 : 346320;  // else a second return
    t.push_back(std::ldexp(static_cast<double>(ticks), -35));
  }
  return t;
}

}  // namespace

TEST_CASE("the sequence order predicts each point from the three before it", "[attributes][order]") {
  const CodingOrder order = CodingOrder::in_sequence(5);
  REQUIRE(order.size() == 5);
  for (std::size_t p = 0; p < 5; ++p) CHECK(order.point(p) == p);
  CHECK(order.predictors(0).empty());
  REQUIRE(order.predictors(1).size() == 1);
  REQUIRE(order.predictors(4).size() == 3);
  CHECK(order.predictors(4)[0].position == 3);
  CHECK(order.predictors(4)[2].position == 1);
  CHECK(order.weights(4).inverse_distance[1] == 1.0 / 9);
}

TEST_CASE("GPS time in scan order takes the recurring scheme and comes back exactly", "[attributes][coder]") {
  const std::vector<double> t = pulse_times(20000);
  const AttributeCoding coding{AttributeKind::Continuous, std::ldexp(1.0, -35)};
  const CodingOrder order = CodingOrder::in_sequence(t.size());
  const auto bytes = sspc::engine::encode_attribute(coding, order, t);
  CHECK(bytes[0] == static_cast<std::uint8_t>(AttributeScheme::ContinuousRecurring));
  INFO(8.0 * bytes.size() / t.size() << " bits per point");
  CHECK(bytes.size() < t.size() / 2);  // under 4 bits a point for gaps of 19 bits
  const auto back = sspc::engine::decode_attribute(coding, order, bytes, t.size(), "gps");
  for (std::size_t i = 0; i < t.size(); ++i) REQUIRE(back[i] == t[i]);
}

TEST_CASE("a recurring rank past the table is refused", "[attributes][coder]") {
  const std::vector<double> t = pulse_times(3000);
  const AttributeCoding coding{AttributeKind::Continuous, std::ldexp(1.0, -35)};
  const CodingOrder order = CodingOrder::in_sequence(t.size());
  const auto bytes = sspc::engine::encode_attribute(coding, order, t);
  REQUIRE(bytes[0] == static_cast<std::uint8_t>(AttributeScheme::ContinuousRecurring));
  std::mt19937 rng(1);
  int refused = 0;
  for (int trial = 0; trial < 200; ++trial) {
    auto damaged = bytes;
    damaged[8 + rng() % (damaged.size() - 8)] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    try {
      const auto back = sspc::engine::decode_attribute(coding, order, damaged, t.size(), "gps");
      REQUIRE(back.size() == t.size());
    } catch (const sspc::Error&) {
      ++refused;
    }
  }
  CHECK(refused > 150);  // a damaged range-coded stream rarely ends exactly
}
