#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <vector>

#include "engine/coding/integer_models.hpp"
#include "error/error.hpp"
#include "tests/error_test_support.hpp"
#include "test_random.hpp"

using sspc::Error;
using sspc::ErrorCode;
using sspc::test::code_of;
using sspc::engine::BitTreeModel;
using sspc::engine::RangeDecoder;
using sspc::engine::RangeEncoder;
using sspc::engine::SignedIntModel;
using sspc::engine::SymbolModel;
using sspc::engine::UnsignedIntModel;
using sspc::test::SplitMix64;

namespace {

using Bytes = std::vector<std::uint8_t>;

// Codes `values` with one model per context (value index modulo contexts),
// decodes them back and checks the stream ends exactly.
template <class Model, class Value, class... Args>
void check_round_trip(const std::vector<Value>& values, int contexts, Args... args) {
  RangeEncoder enc;
  std::vector<Model> models(static_cast<std::size_t>(contexts), Model(args...));
  for (std::size_t i = 0; i < values.size(); ++i) {
    models[i % models.size()].encode(enc, values[i]);
  }
  const Bytes bytes = enc.finish();
  RangeDecoder dec(bytes, "round trip");
  std::vector<Model> dmodels(static_cast<std::size_t>(contexts), Model(args...));
  for (std::size_t i = 0; i < values.size(); ++i) {
    REQUIRE(dmodels[i % dmodels.size()].decode(dec) == values[i]);
  }
  CHECK(dec.at_exact_end());
}

std::vector<std::uint32_t> unsigned_samples(std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<std::uint32_t> values = {0, 1, 2, 3, 0xFFFFFFFFu, 0x80000000u,
                                       0x7FFFFFFFu, 0xFFFFFFFEu};
  for (int bit = 0; bit < 32; ++bit) {
    const std::uint32_t p = 1u << bit;
    values.insert(values.end(), {p - 1, p, p + 1});
  }
  for (int i = 0; i < 30000; ++i) {
    switch (rng.below(4)) {
      case 0: values.push_back(static_cast<std::uint32_t>(rng.next())); break;
      case 1: values.push_back(static_cast<std::uint32_t>(rng.geometric(0.7))); break;
      case 2: values.push_back(static_cast<std::uint32_t>(rng.geometric(0.999))); break;
      default: values.push_back(static_cast<std::uint32_t>(rng.next() >> (32 + rng.below(32))));
    }
  }
  return values;
}

}  // namespace

TEST_CASE("bit tree symbols round-trip at every width", "[integer_models]") {
  for (int bits = 0; bits <= 12; ++bits) {
    SplitMix64 rng(static_cast<std::uint64_t>(bits));
    std::vector<std::uint32_t> symbols;
    for (int i = 0; i < 5000; ++i) {
      // Skewed towards small symbols so that the tree has something to learn.
      const std::uint64_t s = std::min<std::uint64_t>(rng.geometric(0.9), (1u << bits) - 1);
      symbols.push_back(static_cast<std::uint32_t>(i % 3 == 0 ? rng.below(1u << bits) : s));
    }
    check_round_trip<BitTreeModel>(symbols, 2, bits);
  }
  check_round_trip<BitTreeModel>(std::vector<std::uint32_t>{65535, 0, 12345}, 1, 16);
}

TEST_CASE("bit tree arguments are validated", "[integer_models]") {
  CHECK(code_of([] { BitTreeModel(-1); }) == ErrorCode::InvalidArgument);
  CHECK(code_of([] { BitTreeModel(17); }) == ErrorCode::InvalidArgument);
  BitTreeModel tree(3);
  RangeEncoder enc;
  CHECK(code_of([&] { tree.encode(enc, 8); }) == ErrorCode::InvalidArgument);
}

TEST_CASE("unsigned integers round-trip over their whole range", "[integer_models]") {
  check_round_trip<UnsignedIntModel>(unsigned_samples(1), 1);
  check_round_trip<UnsignedIntModel>(unsigned_samples(2), 5);
}

TEST_CASE("signed integers round-trip including the extremes", "[integer_models]") {
  SplitMix64 rng(8);
  const std::int64_t max = SignedIntModel::kMaxMagnitude;
  std::vector<std::int64_t> values = {0, 1, -1, 2, -2, max, -max, max - 1, -(max - 1),
                                      std::numeric_limits<std::int32_t>::min(),
                                      std::numeric_limits<std::int32_t>::max()};
  for (int i = 0; i < 30000; ++i) {
    const auto magnitude = static_cast<std::int64_t>(
        rng.below(3) == 0 ? rng.next() >> 32 : rng.geometric(0.8));
    values.push_back(rng.below(2) ? magnitude : -magnitude);
  }
  check_round_trip<SignedIntModel>(values, 1);
  check_round_trip<SignedIntModel>(values, 3);
}

TEST_CASE("signed integers beyond 2^32 are InvalidArgument", "[integer_models]") {
  SignedIntModel model;
  RangeEncoder enc;
  CHECK(code_of([&] { model.encode(enc, SignedIntModel::kMaxMagnitude + 1); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] { model.encode(enc, -SignedIntModel::kMaxMagnitude - 1); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] { model.encode(enc, std::numeric_limits<std::int64_t>::min()); }) ==
        ErrorCode::InvalidArgument);
}

TEST_CASE("symbols round-trip for alphabets of 1 to 4096", "[integer_models]") {
  for (std::uint32_t n : {1u, 2u, 3u, 5u, 255u, 256u, 257u, 1000u, 4095u, 4096u}) {
    SplitMix64 rng(n);
    std::vector<std::uint32_t> symbols = {0, n - 1};
    for (int i = 0; i < 6000; ++i) {
      symbols.push_back(static_cast<std::uint32_t>(
          i % 2 ? rng.below(n) : std::min<std::uint64_t>(rng.geometric(0.8), n - 1)));
    }
    check_round_trip<SymbolModel>(symbols, 2, n);
  }
}

TEST_CASE("an alphabet of one symbol costs nothing", "[integer_models]") {
  RangeEncoder enc;
  SymbolModel model(1);
  for (int i = 0; i < 1000; ++i) model.encode(enc, 0);
  CHECK(enc.finish().empty());
}

TEST_CASE("symbol model arguments are validated", "[integer_models]") {
  CHECK(code_of([] { SymbolModel(0); }) == ErrorCode::InvalidArgument);
  CHECK(code_of([] { SymbolModel(4097); }) == ErrorCode::InvalidArgument);
  SymbolModel model(3);
  RangeEncoder enc;
  CHECK(code_of([&] { model.encode(enc, 3); }) == ErrorCode::InvalidArgument);
}

TEST_CASE("a decoded symbol outside the alphabet is Corrupted", "[integer_models]") {
  // A 2-bit tree codes exactly what SymbolModel(3) would, plus symbol 3.
  RangeEncoder enc;
  BitTreeModel tree(2);
  tree.encode(enc, 1);
  tree.encode(enc, 3);
  const Bytes bytes = enc.finish();
  RangeDecoder dec(bytes, "tile 7 atoms stream");
  SymbolModel model(3);
  CHECK(model.decode(dec) == 1);
  try {
    model.decode(dec);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::Corrupted);
    CHECK_THAT(e.what(), Catch::StartsWith("tile 7 atoms stream: symbol 3 outside an alphabet of 3"));
  }
}

TEST_CASE("a bit length over 32 is Corrupted", "[integer_models]") {
  // The length tree is the first thing an UnsignedIntModel codes.
  RangeEncoder enc;
  BitTreeModel lengths(6);
  lengths.encode(enc, 33);
  const Bytes bytes = enc.finish();
  RangeDecoder dec(bytes, "lengths");
  UnsignedIntModel model;
  CHECK(code_of([&] { model.decode(dec); }) == ErrorCode::Corrupted);
}

TEST_CASE("all models interleaved in one stream round-trip", "[integer_models]") {
  SplitMix64 rng(77);
  struct Op {
    int kind;
    int context;
    std::int64_t value;
  };
  std::vector<Op> ops;
  for (int i = 0; i < 60000; ++i) {
    const int kind = static_cast<int>(rng.below(4));
    const int context = static_cast<int>(rng.below(3));
    std::int64_t value = 0;
    switch (kind) {
      case 0: value = static_cast<std::int64_t>(rng.geometric(0.9)); break;
      case 1: value = static_cast<std::int64_t>(rng.geometric(0.6)) * (rng.below(2) ? 1 : -1); break;
      case 2: value = static_cast<std::int64_t>(rng.below(300)); break;
      default: value = static_cast<std::int64_t>(rng.below(2)); break;
    }
    ops.push_back({kind, context, value});
  }
  struct Models {
    std::vector<UnsignedIntModel> u = std::vector<UnsignedIntModel>(3);
    std::vector<SignedIntModel> s = std::vector<SignedIntModel>(3);
    std::vector<SymbolModel> sym = std::vector<SymbolModel>(3, SymbolModel(300));
    std::vector<sspc::engine::BitModel> bit = std::vector<sspc::engine::BitModel>(3);
  };
  Models em;
  RangeEncoder enc;
  for (const auto& op : ops) {
    switch (op.kind) {
      case 0: em.u[op.context].encode(enc, static_cast<std::uint32_t>(op.value)); break;
      case 1: em.s[op.context].encode(enc, op.value); break;
      case 2: em.sym[op.context].encode(enc, static_cast<std::uint32_t>(op.value)); break;
      default: enc.encode(op.value != 0, em.bit[op.context]); break;
    }
  }
  const Bytes bytes = enc.finish();
  Models dm;
  RangeDecoder dec(bytes, "interleaved");
  for (const auto& op : ops) {
    switch (op.kind) {
      case 0: REQUIRE(dm.u[op.context].decode(dec) == static_cast<std::uint32_t>(op.value)); break;
      case 1: REQUIRE(dm.s[op.context].decode(dec) == op.value); break;
      case 2: REQUIRE(dm.sym[op.context].decode(dec) == static_cast<std::uint32_t>(op.value)); break;
      default: REQUIRE(dec.decode(dm.bit[op.context]) == (op.value != 0)); break;
    }
  }
  CHECK(dec.at_exact_end());
}

TEST_CASE("garbage through the integer models only ever throws Corrupted",
          "[integer_models]") {
  std::size_t rejected = 0;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    const Bytes garbage = sspc::test::random_bytes(seed % 97, seed);
    RangeDecoder dec(garbage, "garbage");
    UnsignedIntModel u;
    SignedIntModel s;
    SymbolModel sym(1000);
    try {
      for (int i = 0; i < 300; ++i) {
        u.decode(dec);
        const std::int64_t v = s.decode(dec);  // never out of range
        REQUIRE(v >= -SignedIntModel::kMaxMagnitude);
        REQUIRE(v <= SignedIntModel::kMaxMagnitude);
        const std::uint32_t symbol = sym.decode(dec);
        REQUIRE(symbol < 1000u);
      }
    } catch (const Error& e) {
      REQUIRE(e.code() == ErrorCode::Corrupted);
      ++rejected;
    }
  }
  CHECK(rejected > 0);
}
