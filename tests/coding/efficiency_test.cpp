#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/coding/integer_models.hpp"
#include "engine/coding/range_coder.hpp"
#include "test_random.hpp"

using sspc::engine::BitModel;
using sspc::engine::RangeDecoder;
using sspc::engine::RangeEncoder;
using sspc::engine::SignedIntModel;
using sspc::engine::UnsignedIntModel;
using sspc::test::SplitMix64;

namespace {

// Entropy in bits of the geometric law P(v) = (1 - q) q^v.
double geometric_entropy(double q) {
  return (-(1.0 - q) * std::log2(1.0 - q) - q * std::log2(q)) / (1.0 - q);
}

}  // namespace

TEST_CASE("a stationary Bernoulli source codes within 3% of its entropy",
          "[efficiency]") {
  constexpr std::size_t kCount = 1000000;
  for (double p : {0.05, 0.2}) {
    SplitMix64 rng(static_cast<std::uint64_t>(p * 1000));
    std::vector<bool> bits(kCount);
    for (std::size_t i = 0; i < kCount; ++i) bits[i] = rng.bernoulli(p);
    RangeEncoder enc;
    BitModel model;
    for (bool b : bits) enc.encode(b, model);
    const auto bytes = enc.finish();

    RangeDecoder dec(bytes, "bernoulli");
    BitModel dmodel;
    for (bool b : bits) REQUIRE(dec.decode(dmodel) == b);
    REQUIRE(dec.at_exact_end());

    const double entropy_bits = static_cast<double>(kCount) * sspc::test::binary_entropy(p);
    const double ratio = static_cast<double>(bytes.size()) * 8.0 / entropy_bits;
    INFO("p = " << p << ": " << bytes.size() << " bytes, ratio to n.H(p) " << ratio);
    CHECK(ratio < 1.03);
  }
}

TEST_CASE("geometric integers code close to their entropy", "[efficiency]") {
  constexpr std::size_t kCount = 200000;
  for (double q : {0.5, 0.9, 0.99, 0.999, 0.9999}) {
    SplitMix64 rng(static_cast<std::uint64_t>(q * 1e5));
    std::vector<std::uint32_t> values(kCount);
    for (auto& v : values) v = static_cast<std::uint32_t>(rng.geometric(q));
    RangeEncoder enc;
    UnsignedIntModel model;
    for (auto v : values) model.encode(enc, v);
    const auto bytes = enc.finish();

    RangeDecoder dec(bytes, "geometric");
    UnsignedIntModel dmodel;
    for (auto v : values) REQUIRE(dmodel.decode(dec) == v);
    REQUIRE(dec.at_exact_end());

    const double entropy_bits = static_cast<double>(kCount) * geometric_entropy(q);
    const double ratio = static_cast<double>(bytes.size()) * 8.0 / entropy_bits;
    INFO("geometric q = " << q << ": " << bytes.size() << " bytes, ratio " << ratio);
    CHECK(ratio < 1.025);
  }
}

TEST_CASE("two-sided geometric integers code close to their entropy",
          "[efficiency]") {
  constexpr std::size_t kCount = 200000;
  for (double q : {0.3, 0.8, 0.97}) {
    SplitMix64 rng(static_cast<std::uint64_t>(q * 1e4));
    std::vector<std::int64_t> values(kCount);
    for (auto& v : values) {
      const auto m = static_cast<std::int64_t>(rng.geometric(q));
      v = rng.below(2) ? m : -m;
    }
    RangeEncoder enc;
    SignedIntModel model;
    for (auto v : values) model.encode(enc, v);
    const auto bytes = enc.finish();

    RangeDecoder dec(bytes, "laplace");
    SignedIntModel dmodel;
    for (auto v : values) REQUIRE(dmodel.decode(dec) == v);
    REQUIRE(dec.at_exact_end());

    // P(0) = 1 - q; P(+-m) = q^m (1 - q) / 2 for m >= 1.
    const double entropy = geometric_entropy(q) + q;
    const double ratio = static_cast<double>(bytes.size()) * 8.0 /
                         (static_cast<double>(kCount) * entropy);
    INFO("two-sided q = " << q << ": " << bytes.size() << " bytes, ratio " << ratio);
    CHECK(ratio < 1.025);
  }
}
