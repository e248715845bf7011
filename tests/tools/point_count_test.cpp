// Point counts with K/M/G suffixes, and every way to get one wrong.
#include "tools/synth/point_count.hpp"

#include <catch2/catch.hpp>
#include <cstdint>

#include "tests/tools/synth_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::tools::parse_point_count;
using sspc::tools::test::require_error;

constexpr std::uint64_t kLimit = 10'000'000'000ull;

}  // namespace

TEST_CASE("point counts parse with decimal suffixes", "[synth][count]") {
  CHECK(parse_point_count("1", kLimit) == 1);
  CHECK(parse_point_count("123457", kLimit) == 123457);
  CHECK(parse_point_count("64K", kLimit) == 64000);
  CHECK(parse_point_count("64k", kLimit) == 64000);
  CHECK(parse_point_count("1M", kLimit) == 1000000);
  CHECK(parse_point_count("10M", kLimit) == 10000000);
  CHECK(parse_point_count("1.5M", kLimit) == 1500000);
  CHECK(parse_point_count("0.25K", kLimit) == 250);
  CHECK(parse_point_count(".5K", kLimit) == 500);
  CHECK(parse_point_count("2G", kLimit) == 2000000000);
  CHECK(parse_point_count("10G", kLimit) == kLimit);
  CHECK(parse_point_count("10000000000", kLimit) == kLimit);
}

TEST_CASE("malformed or out-of-range point counts are rejected", "[synth][count][errors]") {
  for (const char* text : {"", "K", "-5", "1e6", "1.2.3", "1 M", "+3", "x1"})
    require_error([&] { parse_point_count(text, kLimit); }, ErrorCode::InvalidArgument,
                  "not a number");
  require_error([] { parse_point_count("abc", kLimit); }, ErrorCode::InvalidArgument,
                "point count 'abc'");
  require_error([] { parse_point_count("5X", kLimit); }, ErrorCode::InvalidArgument, "suffix");
  require_error([] { parse_point_count("1.0005K", kLimit); }, ErrorCode::InvalidArgument,
                "whole number");
  require_error([] { parse_point_count("1.5", kLimit); }, ErrorCode::InvalidArgument,
                "whole number");
  require_error([] { parse_point_count("0", kLimit); }, ErrorCode::InvalidArgument, "outside");
  require_error([] { parse_point_count("0.0001K", kLimit); }, ErrorCode::InvalidArgument,
                "whole number");
  require_error([] { parse_point_count("10000000001", kLimit); }, ErrorCode::InvalidArgument,
                "outside");
  require_error([] { parse_point_count("11G", kLimit); }, ErrorCode::InvalidArgument, "outside");
  require_error([] { parse_point_count("99999999999999999999999", kLimit); },
                ErrorCode::InvalidArgument, "too large");
  require_error([] { parse_point_count("1.0000000001M", kLimit); }, ErrorCode::InvalidArgument,
                "decimals");
}
