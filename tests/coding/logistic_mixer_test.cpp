#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "engine/coding/logistic_mixer.hpp"
#include "engine/coding/range_coder.hpp"
#include "test_random.hpp"

using sspc::engine::LogisticMixer;
using sspc::engine::RangeDecoder;
using sspc::engine::RangeEncoder;
using sspc::test::SplitMix64;

namespace {

// Bits with P(1) = 0.9, and two inputs: one that knows it, one that says 1/2.
struct Source {
  SplitMix64 rng{3};
  bool next() { return rng.bernoulli(0.9); }
  static std::array<int, LogisticMixer::kInputs> inputs() {
    std::array<int, LogisticMixer::kInputs> in{};
    in[0] = LogisticMixer::stretch(2048);
    in[1] = LogisticMixer::stretch(3686);  // 0.9 at 12 bits
    in.back() = LogisticMixer::kBias;
    return in;
  }
};

}  // namespace

TEST_CASE("stretch is odd and monotone around one half", "[mixer]") {
  REQUIRE(LogisticMixer::stretch(2048) >= 0);
  REQUIRE(LogisticMixer::stretch(2047) <= 0);
  for (std::uint32_t p = 1; p < 4096; ++p) REQUIRE(LogisticMixer::stretch(p) >= LogisticMixer::stretch(p - 1));
  REQUIRE(LogisticMixer::stretch(100) == -LogisticMixer::stretch(4095 - 100));
}

TEST_CASE("the mixer moves its weight to the informative input", "[mixer]") {
  LogisticMixer mixer(1);
  Source source;
  std::uint32_t p = 0;
  for (int i = 0; i < 20000; ++i) {
    p = mixer.mix(Source::inputs(), 0);
    mixer.update(source.next());
  }
  // Within a few percent of 0.9 once it has learnt.
  REQUIRE(p > 3500);
  REQUIRE(p < 3850);
}

TEST_CASE("bits coded with mixed probabilities decode back exactly", "[mixer]") {
  std::vector<bool> bits;
  Source source;
  for (int i = 0; i < 5000; ++i) bits.push_back(source.next());
  RangeEncoder enc;
  {
    LogisticMixer mixer(2);
    for (std::size_t i = 0; i < bits.size(); ++i) {
      const std::uint32_t p_one = mixer.mix(Source::inputs(), static_cast<int>(i % 2));
      enc.encode(bits[i], (4096 - p_one) << 4);
      mixer.update(bits[i]);
    }
  }
  const std::vector<std::uint8_t> bytes = enc.finish();
  // Close to the entropy of the source, 0.469 bits.
  REQUIRE(8.0 * static_cast<double>(bytes.size()) / static_cast<double>(bits.size()) < 0.5);
  RangeDecoder dec(bytes, "mixed bits");
  LogisticMixer mixer(2);
  for (std::size_t i = 0; i < bits.size(); ++i) {
    const std::uint32_t p_one = mixer.mix(Source::inputs(), static_cast<int>(i % 2));
    const bool bit = dec.decode((4096 - p_one) << 4);
    REQUIRE(bit == bits[i]);
    mixer.update(bit);
  }
  REQUIRE(dec.at_exact_end());
}
