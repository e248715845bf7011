// The LAZ arithmetic coder and integer coder: encode -> decode round trips
// of modelled bits and symbols, raw bits and integers with contexts, and a
// decoder that never reads past its bytes.
#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "io/laz/laz_arithmetic_coder.hpp"
#include "io/laz/laz_integer_coder.hpp"

namespace sspc::io::laz {

TEST_CASE("laz arithmetic coder round trips bits, symbols and raw bits", "[laz][coder]") {
  std::mt19937 rng(7);
  struct Op {
    int kind;
    std::uint32_t value;
    unsigned bits;
  };
  std::vector<Op> ops;
  for (int i = 0; i < 200000; ++i) {
    const int kind = static_cast<int>(rng() % 6);
    switch (kind) {
      case 0: ops.push_back({0, (rng() % 10) < 8 ? 0u : 1u, 0}); break;  // skewed bit
      case 1: ops.push_back({1, static_cast<std::uint32_t>(rng() % 5 == 0 ? rng() % 300 : rng() % 4), 0}); break;
      case 2: ops.push_back({2, static_cast<std::uint32_t>(rng() % 12), 0}); break;
      case 3: {
        const unsigned b = 1 + rng() % 32;
        ops.push_back({3, b == 32 ? static_cast<std::uint32_t>(rng()) : static_cast<std::uint32_t>(rng()) & ((1u << b) - 1), b});
        break;
      }
      case 4: ops.push_back({4, static_cast<std::uint32_t>(rng()), 0}); break;
      default: ops.push_back({5, static_cast<std::uint32_t>(rng()), 0}); break;
    }
  }
  ArithmeticBitModel bit_e, bit_d;
  ArithmeticSymbolModel big_e(300), big_d(300), small_e(12), small_d(12);
  ArithmeticEncoder enc;
  for (const auto& op : ops) {
    switch (op.kind) {
      case 0: enc.encode_bit(bit_e, op.value); break;
      case 1: enc.encode_symbol(big_e, op.value); break;
      case 2: enc.encode_symbol(small_e, op.value); break;
      case 3: enc.write_bits(op.bits, op.value); break;
      case 4: enc.write_int(op.value); break;
      default: enc.write_short(op.value & 0xFFFF); break;
    }
  }
  enc.write_int64(0x0123456789ABCDEFull);
  const auto bytes = enc.finish();
  ArithmeticDecoder dec(bytes);
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const auto& op = ops[i];
    std::uint32_t got = 0;
    switch (op.kind) {
      case 0: got = dec.decode_bit(bit_d); break;
      case 1: got = dec.decode_symbol(big_d); break;
      case 2: got = dec.decode_symbol(small_d); break;
      case 3: got = dec.read_bits(op.bits); break;
      case 4: got = dec.read_int(); break;
      default: got = dec.read_short(); break;
    }
    const std::uint32_t want = op.kind == 5 ? (op.value & 0xFFFF) : op.value;
    if (got != want) FAIL("op " << i << " kind " << op.kind << ": " << got << " != " << want);
  }
  CHECK(dec.read_int64() == 0x0123456789ABCDEFull);
  CHECK_FALSE(dec.overran());
  CHECK(dec.position() == bytes.size());
}

TEST_CASE("laz arithmetic coder compresses a skewed source", "[laz][coder]") {
  ArithmeticBitModel m;
  ArithmeticEncoder enc;
  for (int i = 0; i < 80000; ++i) enc.encode_bit(m, i % 50 == 0 ? 1u : 0u);
  const auto bytes = enc.finish();
  // Entropy of p = 0.02 is 0.14 bits: well under 2 kB.
  CHECK(bytes.size() < 2000);
}

TEST_CASE("laz arithmetic decoder stops at the end of its bytes", "[laz][coder]") {
  const std::vector<std::uint8_t> bytes{0x12, 0x34};
  ArithmeticDecoder dec(bytes);
  CHECK(dec.overran());
  ArithmeticSymbolModel m(256);
  for (int i = 0; i < 100; ++i) CHECK(dec.decode_symbol(m) < 256);
  CHECK(dec.overran());
  // All 0xFF (value at the interval's top) keeps the table look-ups inside.
  const std::vector<std::uint8_t> top(64, 0xFF);
  ArithmeticDecoder dec2(top);
  ArithmeticSymbolModel m2(2048);
  for (int i = 0; i < 200; ++i) CHECK(dec2.decode_symbol(m2) < 2048);
}

TEST_CASE("laz integer coder round trips values with contexts", "[laz][coder]") {
  for (std::uint32_t bits : {8u, 16u, 32u}) {
    CAPTURE(bits);
    std::mt19937 rng(bits);
    IntegerCoder ce(bits, 4), cd(bits, 4);
    struct V {
      std::int32_t pred, real;
      std::uint32_t ctx;
    };
    std::vector<V> values;
    for (int i = 0; i < 50000; ++i) {
      std::int32_t pred, real;
      if (bits == 32) {
        pred = static_cast<std::int32_t>(rng());
        const int mode = static_cast<int>(rng() % 4);
        real = mode == 0   ? static_cast<std::int32_t>(rng())
               : mode == 1 ? static_cast<std::int32_t>(static_cast<std::uint32_t>(pred) + rng() % 7 - 3)
               : mode == 2 ? std::numeric_limits<std::int32_t>::min()
                           : pred;
      } else {
        const std::uint32_t mask = (1u << bits) - 1;
        pred = static_cast<std::int32_t>(rng() & mask);
        real = static_cast<std::int32_t>(rng() % 3 == 0 ? rng() & mask : (static_cast<std::uint32_t>(pred) + rng() % 9 - 4) & mask);
      }
      values.push_back({pred, real, static_cast<std::uint32_t>(rng() % 4)});
    }
    ArithmeticEncoder enc;
    std::vector<std::uint32_t> ks;
    for (const auto& v : values) {
      ce.encode(enc, v.pred, v.real, v.ctx);
      ks.push_back(ce.k());
    }
    const auto bytes = enc.finish();
    ArithmeticDecoder dec(bytes);
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::int32_t got = cd.decode(dec, values[i].pred, values[i].ctx);
      if (got != values[i].real || cd.k() != ks[i]) {
        FAIL("value " << i << ": " << got << " != " << values[i].real);
      }
    }
    CHECK_FALSE(dec.overran());
  }
}

TEST_CASE("laz integer coder with a range, and reset gives fresh models", "[laz][coder]") {
  IntegerCoder ce(0, 1, 8, 1000), cd(0, 1, 8, 1000);
  ArithmeticEncoder enc;
  for (int round = 0; round < 2; ++round) {
    for (int i = 0; i < 3000; ++i) ce.encode(enc, (i * 7) % 1000, (i * 13) % 1000);
    ce.reset();
  }
  const auto bytes = enc.finish();
  ArithmeticDecoder dec(bytes);
  for (int round = 0; round < 2; ++round) {
    for (int i = 0; i < 3000; ++i) REQUIRE(cd.decode(dec, (i * 7) % 1000) == (i * 13) % 1000);
    cd.reset();
  }
}

}  // namespace sspc::io::laz
