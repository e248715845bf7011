#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include <zstd.h>

#include "engine/coding/zstd_stream.hpp"
#include "error/error.hpp"
#include "test_random.hpp"

using sspc::Error;
using sspc::ErrorCode;
using sspc::engine::zstd_compress;
using sspc::engine::zstd_decompress;

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes compressible_bytes(std::size_t n) {
  sspc::test::SplitMix64 rng(4);
  Bytes out(n);
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = static_cast<std::uint8_t>((i / 16) % 7 + (rng.below(8) == 0 ? rng.below(4) : 0));
  }
  return out;
}

Error error_of(auto&& action) {
  try {
    action();
  } catch (const Error& e) {
    return e;
  }
  FAIL("no sspc::Error thrown");
  return Error(ErrorCode::Internal, "");
}

// A frame made through the streaming API without a declared content size.
Bytes frame_without_size(const Bytes& input) {
  ZSTD_CCtx* cctx = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_contentSizeFlag, 0);
  Bytes out(ZSTD_compressBound(input.size()));
  const std::size_t n = ZSTD_compress2(cctx, out.data(), out.size(), input.data(), input.size());
  ZSTD_freeCCtx(cctx);
  REQUIRE_FALSE(ZSTD_isError(n));
  out.resize(n);
  return out;
}

}  // namespace

TEST_CASE("zstd frames round-trip at several levels", "[zstd]") {
  const Bytes inputs[] = {Bytes{}, Bytes{42}, compressible_bytes(100000),
                          sspc::test::random_bytes(5000, 9)};
  for (const auto& input : inputs) {
    for (int level : {1, 3, 9, 19}) {
      const Bytes frame = zstd_compress(input, level);
      CHECK(zstd_decompress(frame, input.size(), "round trip") == input);
      CHECK(zstd_compress(input, level) == frame);  // deterministic
    }
  }
  const Bytes big = compressible_bytes(100000);
  CHECK(zstd_compress(big, 3).size() < big.size() / 4);
}

TEST_CASE("a declared size over the limit is rejected before decoding", "[zstd]") {
  const Bytes input = compressible_bytes(1000);
  const Bytes frame = zstd_compress(input, 3);
  const Error e = error_of([&] { zstd_decompress(frame, 999, "tile 2 densities stream"); });
  CHECK(e.code() == ErrorCode::LimitExceeded);
  CHECK(std::string(e.what()) ==
        "tile 2 densities stream: zstd frame declares 1000 bytes, over the limit of 999");
  CHECK(zstd_decompress(frame, 1000, "exact limit") == input);
}

TEST_CASE("damaged zstd frames are Corrupted and name the stream", "[zstd]") {
  const Bytes input = compressible_bytes(20000);
  const Bytes frame = zstd_compress(input, 3);

  SECTION("empty input") {
    const Error e = error_of([&] { zstd_decompress({}, 100, "ctx-empty"); });
    CHECK(e.code() == ErrorCode::Corrupted);
    CHECK_THAT(e.what(), Catch::StartsWith("ctx-empty: zstd frame"));
  }
  SECTION("truncated at every length") {
    for (std::size_t n = 0; n < frame.size(); n += 1 + n / 8) {
      const Bytes cut(frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(n));
      CHECK(error_of([&] { zstd_decompress(cut, input.size(), "cut"); }).code() ==
            ErrorCode::Corrupted);
    }
  }
  SECTION("trailing bytes") {
    Bytes longer = frame;
    longer.push_back(0);
    CHECK(error_of([&] { zstd_decompress(longer, input.size(), "trail"); }).code() ==
          ErrorCode::Corrupted);
  }
  SECTION("two concatenated frames") {
    Bytes two = frame;
    two.insert(two.end(), frame.begin(), frame.end());
    CHECK(error_of([&] { zstd_decompress(two, 2 * input.size(), "two"); }).code() ==
          ErrorCode::Corrupted);
  }
  SECTION("no declared content size") {
    const Bytes unsized = frame_without_size(input);
    const Error e = error_of([&] { zstd_decompress(unsized, input.size(), "unsized"); });
    CHECK(e.code() == ErrorCode::Corrupted);
    CHECK(std::string(e.what()) == "unsized: zstd frame does not declare its content size");
  }
  SECTION("random garbage") {
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      const Bytes garbage = sspc::test::random_bytes(1 + seed % 300, seed);
      CHECK(error_of([&] { zstd_decompress(garbage, 1 << 20, "garbage"); }).code() ==
            ErrorCode::Corrupted);
    }
  }
  SECTION("flipped bytes never crash") {
    sspc::test::SplitMix64 rng(12);
    for (int trial = 0; trial < 300; ++trial) {
      Bytes damaged = frame;
      damaged[rng.below(damaged.size())] ^= static_cast<std::uint8_t>(1 + rng.below(255));
      try {
        const Bytes out = zstd_decompress(damaged, input.size(), "flipped");
        CHECK(out.size() <= input.size());
      } catch (const Error& e) {
        const bool expected = e.code() == ErrorCode::Corrupted ||
                              e.code() == ErrorCode::LimitExceeded;
        CHECK(expected);
      }
    }
  }
}

TEST_CASE("an out-of-range zstd level is InvalidArgument", "[zstd]") {
  const Bytes input = {1, 2, 3};
  CHECK(error_of([&] { zstd_compress(input, ZSTD_maxCLevel() + 1); }).code() ==
        ErrorCode::InvalidArgument);
  CHECK(error_of([&] { zstd_compress(input, ZSTD_minCLevel() - 1); }).code() ==
        ErrorCode::InvalidArgument);
}
