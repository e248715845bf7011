#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/coding/range_coder.hpp"
#include "error/error.hpp"
#include "tests/error_test_support.hpp"
#include "test_random.hpp"

using sspc::Error;
using sspc::ErrorCode;
using sspc::engine::BitModel;
using sspc::engine::RangeDecoder;
using sspc::engine::RangeEncoder;
using sspc::test::SplitMix64;

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes encode_bits(const std::vector<bool>& bits, int contexts) {
  RangeEncoder enc;
  std::vector<BitModel> models(static_cast<std::size_t>(contexts));
  for (std::size_t i = 0; i < bits.size(); ++i) enc.encode(bits[i], models[i % models.size()]);
  return enc.finish();
}

std::vector<bool> decode_bits(const Bytes& bytes, std::size_t count, int contexts,
                              RangeDecoder* out_state = nullptr,
                              bool check_each_step = false) {
  RangeDecoder dec(bytes, "bits");
  std::vector<BitModel> models(static_cast<std::size_t>(contexts));
  std::vector<bool> bits(count);
  for (std::size_t i = 0; i < count; ++i) {
    bits[i] = dec.decode(models[i % models.size()]);
    if (check_each_step) REQUIRE_FALSE(dec.overrun());
  }
  if (out_state) *out_state = dec;
  return bits;
}

struct RawItem {
  std::uint64_t value;
  int count;
};

std::vector<RawItem> random_raw_items(std::size_t n, std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<RawItem> items;
  for (std::size_t i = 0; i < n; ++i) {
    const int count = static_cast<int>(rng.below(65));
    const std::uint64_t v = count == 0 ? 0 : rng.next() >> (64 - count);
    items.push_back({v, count});
  }
  return items;
}

Bytes encode_raw(const std::vector<RawItem>& items) {
  RangeEncoder enc;
  for (const auto& item : items) enc.encode_raw_bits(item.value, item.count);
  return enc.finish();
}

// The same arithmetic on an explicit big number: low is a digit vector
// with carries propagated on the spot, so it shares none of the encoder's
// cache and pending-0xFF machinery. Its output is the oracle.
class ReferenceEncoder {
 public:
  void encode(bool bit, BitModel& model) {
    const std::uint32_t bound = (range_ >> 16) * model.p_zero();
    if (bit) {
      add_to_low(bound);
      range_ -= bound;
    } else {
      range_ = bound;
    }
    model.update(bit);
    normalize();
  }
  void encode_raw_bits(std::uint64_t value, int count) {
    while (count > 0) {
      const int k = std::min(count, 16);
      count -= k;
      range_ >>= k;
      add_to_low(static_cast<std::uint64_t>((value >> count) & ((1u << k) - 1)) * range_);
      normalize();
    }
  }
  Bytes finish() {
    std::uint32_t low32 = 0;
    for (std::size_t i = digits_.size() - 4; i < digits_.size(); ++i) low32 = (low32 << 8) | digits_[i];
    int k = 0;
    std::uint64_t step = 1ull << 32;
    while ((step - low32 % step) % step >= range_) {
      ++k;
      step >>= 8;
    }
    add_to_low((step - low32 % step) % step);
    REQUIRE(digits_.front() == 0);
    for (int i = 0; i < 4 - k; ++i) {
      REQUIRE(digits_.back() == 0);
      digits_.pop_back();
    }
    return Bytes(digits_.begin() + 1, digits_.end());
  }

  // Carries that rippled through a 0xFF digit left of the 32-bit window,
  // the case the encoder's pending run exists for.
  std::size_t deep_carries() const { return deep_carries_; }

 private:
  void add_to_low(std::uint64_t amount) {
    for (std::size_t i = digits_.size(); amount != 0; --i) {
      REQUIRE(i > 0);
      if (i + 4 <= digits_.size() && digits_[i - 1] == 0xFF && amount == 1) ++deep_carries_;
      amount += digits_[i - 1];
      digits_[i - 1] = static_cast<std::uint8_t>(amount);
      amount >>= 8;
    }
  }
  void normalize() {
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      digits_.push_back(0);
    }
  }

  Bytes digits_ = Bytes(5, 0);  // the leading zero, then the 32-bit window
  std::uint32_t range_ = 0xFFFFFFFFu;
  std::size_t deep_carries_ = 0;
};

std::size_t longest_ff_run(const Bytes& bytes) {
  std::size_t best = 0;
  std::size_t run = 0;
  for (auto b : bytes) {
    run = b == 0xFF ? run + 1 : 0;
    best = std::max(best, run);
  }
  return best;
}

}  // namespace

TEST_CASE("bit model probabilities warm up and stay in range", "[range_coder]") {
  BitModel model;
  CHECK(model.p_zero() == 32768);
  // Shift 1, then 2 (capped by ceil(log2(n + 2))), for both estimators.
  model.update(false);
  CHECK(model.p_zero() == 49152);
  model.update(false);
  CHECK(model.p_zero() == 53248);
  model.update(true);
  CHECK(model.p_zero() == 53248 - 53248 / 4);

  // Long runs drive both estimators to their limits without leaving (0, 1).
  BitModel zeros;
  BitModel ones;
  for (int i = 0; i < 100000; ++i) {
    zeros.update(false);
    ones.update(true);
    REQUIRE(zeros.p_zero() <= 65535u);
    REQUIRE(ones.p_zero() >= 1u);
  }
  // Shift 6 stops 63 short of the end, shift 7 stops 127 short.
  CHECK(zeros.p_zero() == (65536 - 63 + 65536 - 127) / 2);
  CHECK(ones.p_zero() == (63 + 127) / 2);
}

TEST_CASE("the empty sequence codes to zero bytes", "[range_coder]") {
  RangeEncoder enc;
  const Bytes bytes = enc.finish();
  CHECK(bytes.empty());
  RangeDecoder dec(bytes, "empty");
  CHECK(dec.at_exact_end());
  CHECK_FALSE(dec.overrun());
}

TEST_CASE("bits of every probability round-trip exactly", "[range_coder]") {
  const double probabilities[] = {0.001, 0.01, 0.05, 0.2, 0.5, 0.8, 0.95, 0.99, 0.999};
  for (double p : probabilities) {
    SplitMix64 rng(static_cast<std::uint64_t>(p * 1e6));
    std::vector<bool> bits(100000);
    for (std::size_t i = 0; i < bits.size(); ++i) bits[i] = rng.bernoulli(p);
    const Bytes bytes = encode_bits(bits, 1);
    RangeDecoder state({}, "");
    CHECK(decode_bits(bytes, bits.size(), 1, &state) == bits);
    CHECK(state.at_exact_end());
    CHECK_FALSE(state.overrun());
  }
}

TEST_CASE("interleaved contexts, probabilities and raw bits round-trip",
          "[range_coder]") {
  SplitMix64 rng(5);
  struct Op {
    int kind;  // 0: adaptive bit, 1: raw bits
    int context;
    std::uint64_t value;
    int count;
  };
  std::vector<double> p_of_context(64);
  for (auto& p : p_of_context) p = rng.uniform();
  std::vector<Op> ops;
  for (int i = 0; i < 300000; ++i) {
    if (rng.below(10) == 0) {
      const int count = static_cast<int>(rng.below(65));
      ops.push_back({1, 0, count == 0 ? 0 : rng.next() >> (64 - count), count});
    } else {
      const int context = static_cast<int>(rng.below(64));
      ops.push_back({0, context, rng.bernoulli(p_of_context[context]) ? 1u : 0u, 1});
    }
  }
  RangeEncoder enc;
  std::vector<BitModel> models(64);
  for (const auto& op : ops) {
    if (op.kind == 0) {
      enc.encode(op.value != 0, models[op.context]);
    } else {
      enc.encode_raw_bits(op.value, op.count);
    }
  }
  const Bytes bytes = enc.finish();

  RangeDecoder dec(bytes, "mixed");
  std::vector<BitModel> dmodels(64);
  for (const auto& op : ops) {
    if (op.kind == 0) {
      REQUIRE(dec.decode(dmodels[op.context]) == (op.value != 0));
    } else {
      REQUIRE(dec.decode_raw_bits(op.count) == op.value);
    }
    REQUIRE_FALSE(dec.overrun());
  }
  CHECK(dec.at_exact_end());
}

TEST_CASE("the output matches a big-integer model of the coder", "[range_coder]") {
  // Runs of one certain symbol drive the digits towards 0xFF, so the
  // pending-run and carry paths are exercised far more than by random bits.
  std::size_t longest_run = 0;
  std::size_t deep_carries = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    SplitMix64 rng(seed);
    RangeEncoder enc;
    ReferenceEncoder ref;
    std::vector<BitModel> models(4);
    std::vector<BitModel> ref_models(4);
    const std::size_t segments = rng.below(40);
    for (std::size_t s = 0; s < segments; ++s) {
      const std::size_t length = rng.below(400);
      const int kind = static_cast<int>(rng.below(4));
      for (std::size_t i = 0; i < length; ++i) {
        const std::size_t c = rng.below(4);
        if (kind == 3) {
          const int count = static_cast<int>(rng.below(65));
          const std::uint64_t v = count == 0 ? 0 : rng.next() >> (64 - count);
          enc.encode_raw_bits(v, count);
          ref.encode_raw_bits(v, count);
        } else {
          const bool bit = kind == 0 ? true : kind == 1 ? false : rng.bernoulli(0.5);
          enc.encode(bit, models[c]);
          ref.encode(bit, ref_models[c]);
        }
      }
    }
    const Bytes bytes = enc.finish();
    REQUIRE(bytes == ref.finish());
    deep_carries += ref.deep_carries();
    longest_run = std::max(longest_run, longest_ff_run(bytes));
  }
  INFO("longest 0xFF run " << longest_run << ", carries through 0xFF digits " << deep_carries);
  CHECK(longest_run >= 8);
  CHECK(deep_carries >= 10);
}

TEST_CASE("every short stream ends exactly where the decoder stops",
          "[range_coder]") {
  // Exercises the final flush from many encoder states, including those
  // that leave zero to four bytes implicit and pending carry runs.
  SplitMix64 rng(99);
  std::size_t total_bytes = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const std::size_t n = rng.below(200);
    const double p = rng.uniform();
    std::vector<bool> bits(n);
    for (std::size_t i = 0; i < n; ++i) bits[i] = rng.bernoulli(p);
    const int contexts = 1 + static_cast<int>(rng.below(4));
    const Bytes bytes = encode_bits(bits, contexts);
    total_bytes += bytes.size();
    RangeDecoder state({}, "");
    // A valid stream never reports an overrun, not even mid-way.
    REQUIRE(decode_bits(bytes, n, contexts, &state, true) == bits);
    REQUIRE(state.at_exact_end());
    REQUIRE_FALSE(state.overrun());

    // One extra byte that leaves the decoded bits unchanged is still noticed.
    Bytes longer = bytes;
    longer.push_back(static_cast<std::uint8_t>(rng.next()));
    RangeDecoder extended({}, "");
    if (decode_bits(longer, n, contexts, &extended) == bits) {
      REQUIRE_FALSE(extended.at_exact_end());
    }
  }
  CHECK(total_bytes > 0);
}

TEST_CASE("raw bits round-trip at every width", "[range_coder]") {
  const auto items = random_raw_items(50000, 3);
  std::vector<RawItem> all = items;
  for (int count = 0; count <= 64; ++count) {
    const std::uint64_t top = count == 64 ? ~0ull : (1ull << count) - 1;
    all.push_back({top, count});
    all.push_back({0, count});
  }
  const Bytes bytes = encode_raw(all);
  RangeDecoder dec(bytes, "raw");
  for (const auto& item : all) REQUIRE(dec.decode_raw_bits(item.count) == item.value);
  CHECK(dec.at_exact_end());

  // Raw bits cost one bit each, up to the flush and rounding slack.
  std::uint64_t bit_total = 0;
  for (const auto& item : all) bit_total += static_cast<std::uint64_t>(item.count);
  CHECK(static_cast<double>(bytes.size()) * 8.0 < 1.0005 * static_cast<double>(bit_total) + 64);
}

TEST_CASE("raw bits that do not fit are InvalidArgument", "[range_coder]") {
  RangeEncoder enc;
  using sspc::test::code_of;
  CHECK(code_of([&] { enc.encode_raw_bits(4, 2); }) == ErrorCode::InvalidArgument);
  CHECK(code_of([&] { enc.encode_raw_bits(0, 65); }) == ErrorCode::InvalidArgument);
  CHECK(code_of([&] { enc.encode_raw_bits(0, -1); }) == ErrorCode::InvalidArgument);
  CHECK(code_of([&] { enc.encode_raw_bits(1, 0); }) == ErrorCode::InvalidArgument);
  RangeDecoder dec({}, "raw");
  CHECK(code_of([&] { dec.decode_raw_bits(65); }) == ErrorCode::InvalidArgument);
}

TEST_CASE("a truncated stream of raw bits always overruns", "[range_coder]") {
  // Raw bits consume the same bytes whatever their values, so removing five
  // or more bytes must exceed the at most four implicit zero bytes.
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto items = random_raw_items(100, seed);
    const Bytes bytes = encode_raw(items);
    for (std::size_t cut = 5; cut <= bytes.size(); ++cut) {
      const Bytes truncated(bytes.begin(), bytes.end() - static_cast<std::ptrdiff_t>(cut));
      RangeDecoder dec(truncated, "cut");
      for (const auto& item : items) dec.decode_raw_bits(item.count);
      REQUIRE(dec.overrun());
      REQUIRE_FALSE(dec.at_exact_end());
    }
  }
}

TEST_CASE("a truncated stream never decodes silently", "[range_coder]") {
  // Cutting bytes off either changes the decoded bits (the shortened number
  // falls outside the final interval, since the flush wrote the fewest
  // digits) or leaves them and then overrun() must notice the missing bytes.
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    SplitMix64 rng(seed + 1000);
    const double p = 0.02 + 0.96 * rng.uniform();
    std::vector<bool> bits(1000 + rng.below(2000));
    for (std::size_t i = 0; i < bits.size(); ++i) bits[i] = rng.bernoulli(p);
    const Bytes bytes = encode_bits(bits, 3);
    for (std::size_t cut = 1; cut <= bytes.size(); ++cut) {
      const Bytes truncated(bytes.begin(), bytes.end() - static_cast<std::ptrdiff_t>(cut));
      RangeDecoder state({}, "");
      const bool same = decode_bits(truncated, bits.size(), 3, &state) == bits;
      REQUIRE((!same || state.overrun()));
    }
  }
}

TEST_CASE("garbage decodes without reading out of bounds", "[range_coder]") {
  // Run under SSPC_SANITIZE=ON to check the bounds; here every call must
  // return and the state queries must stay consistent.
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    SplitMix64 rng(seed);
    const Bytes garbage = sspc::test::random_bytes(rng.below(64), seed);
    RangeDecoder dec(garbage, "garbage");
    std::vector<BitModel> models(8);
    for (int i = 0; i < 2000; ++i) {
      if (i % 7 == 0) {
        dec.decode_raw_bits(static_cast<int>(rng.below(65)));
      } else {
        dec.decode(models[rng.below(8)]);
      }
    }
    CHECK(dec.position() >= garbage.size());
    CHECK(!(dec.overrun() && dec.at_exact_end()));
  }
}

TEST_CASE("the stream format is pinned", "[range_coder]") {
  // Bit-exact output across machines: any change to the coder or to the
  // model adaptation (150 updates per context, past the warm-up) shows here.
  SplitMix64 rng(2024);
  RangeEncoder enc;
  std::vector<BitModel> models(2);
  for (int i = 0; i < 300; ++i) {
    enc.encode(rng.bernoulli(0.3), models[i % 2]);
    if (i % 50 == 49) enc.encode_raw_bits(rng.next() >> 52, 12);
  }
  // Computed independently with a big-integer model of the coder.
  const Bytes expected = {
      0x74, 0xF2, 0x13, 0xFC, 0x88, 0xCE, 0x89, 0x6A, 0xC1, 0xE1, 0xA2,
      0x60, 0xFE, 0xA6, 0xC8, 0x66, 0x5F, 0x01, 0xEE, 0x48, 0x8F, 0xB1,
      0xA7, 0x6A, 0x45, 0xC9, 0x44, 0x65, 0xB9, 0x7E, 0x24, 0xDD, 0x39,
      0x46, 0x06, 0x76, 0x74, 0xD0, 0x75, 0xFE, 0xDE, 0x8B, 0x0F};
  CHECK(enc.finish() == expected);
}
