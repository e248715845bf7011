#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "engine/attributes/attribute_coder.hpp"
#include "error/error.hpp"
#include "tests/attributes/attribute_test_support.hpp"
#include "tests/error_test_support.hpp"

using sspc::ErrorCode;
using sspc::engine::AttributeCoding;
using sspc::engine::AttributeKind;
using sspc::engine::CodingOrder;
using sspc::engine::decode_attribute;
using sspc::engine::encode_attribute;
using sspc::test::code_of;

namespace {

using Bytes = std::vector<std::uint8_t>;

constexpr AttributeCoding kCategorical{AttributeKind::Categorical, 1};

AttributeCoding continuous(double step) { return {AttributeKind::Continuous, step}; }

// Encodes, decodes, checks every value within step / 2 and equal to q * step;
// returns the stream.
Bytes check_continuous(const CodingOrder& order, const std::vector<double>& v, double step) {
  const Bytes bytes = encode_attribute(continuous(step), order, v);
  const std::vector<double> out = decode_attribute(continuous(step), order, bytes, v.size(), "test");
  REQUIRE(out.size() == v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    REQUIRE(std::fabs(out[i] - v[i]) <= step / 2 * (1 + 1e-9) + std::fabs(v[i]) * 1e-15);
    REQUIRE(out[i] == static_cast<double>(std::llround(v[i] / step)) * step);
  }
  return bytes;
}

Bytes check_categorical(const CodingOrder& order, const std::vector<double>& v) {
  const Bytes bytes = encode_attribute(kCategorical, order, v);
  const std::vector<double> out = decode_attribute(kCategorical, order, bytes, v.size(), "test");
  REQUIRE(out.size() == v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    REQUIRE(std::bit_cast<std::uint64_t>(out[i]) == std::bit_cast<std::uint64_t>(v[i]));
  }
  return bytes;
}

}  // namespace

TEST_CASE("continuous attributes round trip within half a step", "[attributes][coder]") {
  const auto cloud = sspc::test::generated_cloud(20000, 11);
  const CodingOrder order(cloud.xyz);
  for (const double step : {1.0, 0.25, 1.0 / 256, 7.5}) {
    const Bytes bytes = check_continuous(order, cloud.attribute("smooth"), step);
    INFO("step " << step << ": " << 8.0 * bytes.size() / cloud.size() << " bits per point");
    CHECK(bytes.size() < 4 * cloud.size());
  }
  // Negative values and a tiny spread.
  std::vector<double> v(cloud.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = -3 + 0.001 * static_cast<double>(i % 3);
  check_continuous(order, v, 0.001);
}

TEST_CASE("GPS-time-like values code as 64-bit integers", "[attributes][coder]") {
  const auto cloud = sspc::test::generated_cloud(20000, 12);
  const CodingOrder order(cloud.xyz);
  std::vector<double> t(cloud.size());
  // Scan lines along y, 0.1 s apart, a pulse every 1e-4 s along x; a
  // second flight line 2e5 s later (beyond 2^32 steps of 1e-5 s).
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double x = cloud.xyz[3 * i], y = cloud.xyz[3 * i + 1];
    t[i] = 4.0e8 + 0.1 * std::floor(y * 20) + 1e-4 * std::floor(x * 100) + (x > 5 ? 2.0e5 : 0.0);
  }
  const Bytes bytes = check_continuous(order, t, 1e-5);
  INFO(8.0 * bytes.size() / t.size() << " bits per point, scheme " << sspc::engine::attribute_scheme_name(bytes[0]));
  CHECK(bytes.size() < 4 * t.size());
}

TEST_CASE("categorical attributes round trip exactly", "[attributes][coder]") {
  const auto cloud = sspc::test::generated_cloud(20000, 13);
  const CodingOrder order(cloud.xyz);
  const Bytes classes = check_categorical(order, cloud.attribute("class"));
  INFO(8.0 * classes.size() / cloud.size() << " bits per point");
  CHECK(classes.size() < cloud.size() / 4);
  // Non-integers, -0.0, NaN, infinities, huge integers: the double palette.
  sspc::test::SplitMix64 rng(14);
  const double odd[] = {-0.0, 0.0, NAN, INFINITY, -INFINITY, 0.5, 1e300, -7};
  std::vector<double> v(cloud.size());
  for (double& x : v) x = odd[rng.below(8)];
  check_categorical(order, v);
  // Many distinct integers, negative ones and gaps.
  for (double& x : v) x = static_cast<double>(static_cast<std::int64_t>(rng.below(3000)) * 977 - 1000000);
  check_categorical(order, v);
  // Integers at the 2^53 limits.
  for (double& x : v) x = rng.bernoulli(0.5) ? 9007199254740992.0 : -9007199254740992.0;
  check_categorical(order, v);
}

TEST_CASE("constant and empty attributes cost almost nothing", "[attributes][coder]") {
  const auto cloud = sspc::test::generated_cloud(5000, 15);
  const CodingOrder order(cloud.xyz);
  const std::vector<double> same(cloud.size(), 41.5);
  CHECK(check_continuous(order, same, 0.5).size() <= 3);
  CHECK(check_continuous(order, std::vector<double>(cloud.size(), 4.2e8), 1e-5).size() <= 10);
  CHECK(check_categorical(order, same).size() == 9);
  const CodingOrder none(std::vector<double>{});
  CHECK(encode_attribute(continuous(1), none, {}).empty());
  CHECK(encode_attribute(kCategorical, none, {}).empty());
  CHECK(decode_attribute(continuous(1), none, {}, 0, "test").empty());
  CHECK(decode_attribute(kCategorical, none, {}, 0, "test").empty());
  const CodingOrder one(std::vector<double>{1, 2, 3});
  check_continuous(one, {17.25}, 0.25);
  check_categorical(one, {3});
}

TEST_CASE("a uniform attribute's stream is the one every point count gives, read without an order", "[attributes][coder]") {
  const auto cloud = sspc::test::generated_cloud(3000, 16);
  const CodingOrder order(cloud.xyz);
  for (const double value : {41.5, -3.0, 4.2e8}) {
    const std::vector<double> same(cloud.size(), value);
    const Bytes continuous_stream = encode_uniform_attribute(continuous(0.5), value);
    CHECK(continuous_stream == encode_attribute(continuous(0.5), order, same));
    CHECK(uniform_attribute_value(continuous(0.5), continuous_stream, "test") == value);
    const Bytes categorical_stream = encode_uniform_attribute(kCategorical, value);
    CHECK(categorical_stream == encode_attribute(kCategorical, order, same));
    CHECK(uniform_attribute_value(kCategorical, categorical_stream, "test") == value);
  }
  // Other schemes need the order; a constant stream with a byte after it
  // is refused as decode_attribute refuses it.
  std::vector<double> varied(cloud.size());
  for (std::size_t i = 0; i < varied.size(); ++i) varied[i] = static_cast<double>(i % 7);
  CHECK_FALSE(uniform_attribute_value(continuous(1), encode_attribute(continuous(1), order, varied), "test"));
  CHECK_FALSE(uniform_attribute_value(kCategorical, encode_attribute(kCategorical, order, varied), "test"));
  CHECK_FALSE(uniform_attribute_value(kCategorical, Bytes{}, "test"));
  Bytes padded = encode_uniform_attribute(kCategorical, 2);
  padded.push_back(0);
  CHECK(code_of([&] { uniform_attribute_value(kCategorical, padded, "test"); }) == ErrorCode::Corrupted);
}

TEST_CASE("the encoder refuses what it cannot code", "[attributes][coder]") {
  const CodingOrder order(std::vector<double>{0, 0, 0, 1, 0, 0});
  CHECK(code_of([&] { encode_attribute(continuous(0), order, std::vector<double>{1, 2}); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] { encode_attribute(continuous(1), order, std::vector<double>{1, NAN}); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] { encode_attribute(continuous(1e-10), order, std::vector<double>{1, 1e300}); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] { encode_attribute(continuous(1), order, std::vector<double>{1}); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] { decode_attribute(continuous(1), order, Bytes{0, 2}, 3, "test"); }) ==
        ErrorCode::InvalidArgument);
}

TEST_CASE("damaged attribute streams fail with their error code", "[attributes][coder]") {
  const auto cloud = sspc::test::generated_cloud(4000, 16);
  const CodingOrder order(cloud.xyz);
  const std::size_t n = cloud.size();
  const Bytes smooth = encode_attribute(continuous(0.25), order, cloud.attribute("smooth"));
  const Bytes classes = encode_attribute(kCategorical, order, cloud.attribute("class"));
  const auto decode_smooth = [&](const Bytes& b) { return decode_attribute(continuous(0.25), order, b, n, "tile 3 smooth"); };
  const auto decode_classes = [&](const Bytes& b) { return decode_attribute(kCategorical, order, b, n, "tile 3 class"); };

  SECTION("empty and cut streams are Truncated") {
    CHECK(code_of([&] { decode_smooth({}); }) == ErrorCode::Truncated);
    CHECK(code_of([&] { decode_classes({}); }) == ErrorCode::Truncated);
    for (const std::size_t keep : {std::size_t{1}, std::size_t{2}, smooth.size() / 2, smooth.size() - 8}) {
      CHECK(code_of([&] { decode_smooth(Bytes(smooth.begin(), smooth.begin() + keep)); }) == ErrorCode::Truncated);
    }
    for (const std::size_t keep : {std::size_t{1}, std::size_t{3}, classes.size() / 2}) {
      CHECK(code_of([&] { decode_classes(Bytes(classes.begin(), classes.begin() + keep)); }) == ErrorCode::Truncated);
    }
  }
  SECTION("unknown schemes, wrong kinds and trailing bytes are Corrupted") {
    Bytes b = smooth;
    b[0] = 9;
    CHECK(code_of([&] { decode_smooth(b); }) == ErrorCode::Corrupted);
    CHECK(code_of([&] { decode_classes(smooth); }) == ErrorCode::Corrupted);
    CHECK(code_of([&] { decode_smooth(classes); }) == ErrorCode::Corrupted);
    b = smooth;
    b.insert(b.end(), 40, 0x5A);
    CHECK(code_of([&] { decode_smooth(b); }) == ErrorCode::Corrupted);
    b = classes;
    b.insert(b.end(), 40, 0x5A);
    CHECK(code_of([&] { decode_classes(b); }) == ErrorCode::Corrupted);
    // A constant with a byte after it.
    CHECK(code_of([&] { decode_smooth(Bytes{0, 4, 0}); }) == ErrorCode::Corrupted);
    // A range of zero width outside the constant scheme.
    CHECK(code_of([&] { decode_smooth(Bytes{1, 4, 0, 0}); }) == ErrorCode::Corrupted);
    // A palette of one value, and a palette form that does not exist.
    CHECK(code_of([&] { decode_classes(Bytes{17, 1, 0, 0, 0}); }) == ErrorCode::Corrupted);
    CHECK(code_of([&] { decode_classes(Bytes{17, 2, 7, 0, 0, 0}); }) == ErrorCode::Corrupted);
    // Double palette entries out of order.
    Bytes p = {17, 2, 1};
    for (const double v : {2.0, 1.0}) {
      const auto bits = std::bit_cast<std::uint64_t>(v);
      for (int k = 0; k < 8; ++k) p.push_back(static_cast<std::uint8_t>(bits >> (8 * k)));
    }
    p.push_back(0);
    CHECK(code_of([&] { decode_classes(p); }) == ErrorCode::Corrupted);
  }
  SECTION("declared sizes past their limits are LimitExceeded") {
    // A palette of 2^20 values.
    CHECK(code_of([&] { decode_classes(Bytes{17, 0x80, 0x80, 0x40, 0}); }) == ErrorCode::LimitExceeded);
    // A range of 2^63 steps.
    Bytes b = {1, 0, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x01, 0};
    CHECK(code_of([&] { decode_smooth(b); }) == ErrorCode::LimitExceeded);
    // A constant at 2^61 steps is the limit; one past it is over.
    b = {0, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x40};
    CHECK(decode_smooth(b)[0] == 0x1p61 * 0.25);
    b = {0, 0x82, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x40};
    CHECK(code_of([&] { decode_smooth(b); }) == ErrorCode::LimitExceeded);
  }
  SECTION("flipped bytes never pass unnoticed or crash") {
    sspc::test::SplitMix64 rng(17);
    int failures = 0;
    for (int trial = 0; trial < 200; ++trial) {
      Bytes b = trial % 2 ? smooth : classes;
      b[rng.below(b.size())] ^= static_cast<std::uint8_t>(1 + rng.below(255));
      try {
        trial % 2 ? decode_smooth(b) : decode_classes(b);
      } catch (const sspc::Error& e) {
        CHECK((e.code() == ErrorCode::Corrupted || e.code() == ErrorCode::Truncated ||
               e.code() == ErrorCode::LimitExceeded));
        CHECK(std::string(e.what()).find("tile 3") != std::string::npos);
        ++failures;
      }
    }
    // A flip in the range-coded part usually changes the length it needs.
    CHECK(failures > 150);
  }
}

TEST_CASE("a reference attribute predicts a correlated one", "[attributes][coder]") {
  const auto cloud = sspc::test::generated_cloud(20000, 18);
  const CodingOrder order(cloud.xyz);
  sspc::test::SplitMix64 rng(19);
  // Two channels sharing most of their detail, as colour channels do.
  std::vector<double> green(cloud.size()), red(cloud.size());
  for (std::size_t i = 0; i < green.size(); ++i) {
    const double detail = 30 * rng.uniform();
    green[i] = cloud.attribute("smooth")[i] + detail;
    red[i] = 0.5 * cloud.attribute("smooth")[i] + 1.5 * detail + 2 * rng.uniform();
  }
  const sspc::engine::AttributeReference reference{continuous(1), green};
  const Bytes alone = encode_attribute(continuous(0.5), order, red);
  const Bytes with = encode_attribute(continuous(0.5), order, red, reference);
  INFO(alone.size() << " bytes alone, " << with.size() << " with the reference");
  CHECK(with[0] == static_cast<std::uint8_t>(sspc::engine::AttributeScheme::ContinuousReferenced));
  CHECK(with.size() < alone.size() * 3 / 4);
  // The decoder takes the reference as decoded: the same quantised values.
  const Bytes green_bytes = encode_attribute(continuous(1), order, green);
  const std::vector<double> green_out = decode_attribute(continuous(1), order, green_bytes, green.size(), "green");
  const std::vector<double> out = decode_attribute(continuous(0.5), order, with, red.size(), "red",
                                                   {continuous(1), green_out});
  for (std::size_t i = 0; i < red.size(); ++i) REQUIRE(std::fabs(out[i] - red[i]) <= 0.25);
  CHECK(code_of([&] { decode_attribute(continuous(0.5), order, with, red.size(), "red"); }) == ErrorCode::Corrupted);
  CHECK(code_of([&] { encode_attribute(continuous(0.5), order, red, {kCategorical, green}); }) ==
        ErrorCode::InvalidArgument);
  // The reference's residuals worked out once and given (red and blue share
  // green's): the same stream and the same values.
  const std::vector<std::int64_t> residuals = sspc::engine::reference_residuals(order, reference);
  REQUIRE(residuals.size() == green.size());
  CHECK(residuals[0] == 0);
  CHECK(std::any_of(residuals.begin(), residuals.end(), [](std::int64_t r) { return r != 0; }));
  CHECK(encode_attribute(continuous(0.5), order, red, {continuous(1), green, residuals}) == with);
  CHECK(decode_attribute(continuous(0.5), order, with, red.size(), "red", {continuous(1), green_out, residuals}) == out);
  const std::vector<std::int64_t> short_residuals(residuals.begin(), residuals.end() - 1);
  CHECK(code_of([&] { encode_attribute(continuous(0.5), order, red, {continuous(1), green, short_residuals}); }) ==
        ErrorCode::InvalidArgument);
}

TEST_CASE("suggested steps follow the transfer error", "[attributes][coder]") {
  using sspc::engine::suggested_step;
  CHECK(suggested_step(1, 0) == 1);
  // step^2 / 12 <= mse / 8: mse 200 allows 17.3, so 16.
  CHECK(suggested_step(1, 200) == 16);
  CHECK(suggested_step(1.0 / 256, 1e-3) == 1.0 / 32);
  CHECK(suggested_step(0.5, 1e-9) == 0.5);
  CHECK(code_of([] { suggested_step(0, 1); }) == ErrorCode::InvalidArgument);
}
