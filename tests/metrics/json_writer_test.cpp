// The JSON object writer: exact text, escaping, null for non-finite
// numbers, and numbers that read back to the same double.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>

#include <catch2/catch.hpp>

#include "tools/json_writer.hpp"

using sspc::tools::json_number;
using sspc::tools::json_quote;
using sspc::tools::JsonObjectWriter;

TEST_CASE("an empty object", "[json]") { REQUIRE(JsonObjectWriter().str() == "{}"); }

TEST_CASE("fields of every kind in insertion order", "[json]") {
  JsonObjectWriter inner;
  inner.add_integer("n", -3);
  JsonObjectWriter w;
  w.add_string("name", "bunny")
      .add_unsigned("points", 18446744073709551615ULL)
      .add_integer("offset", std::numeric_limits<std::int64_t>::min())
      .add_number("rmse", 0.5)
      .add_bool("ok", true)
      .add_bool("bad", false)
      .add_null("none")
      .add_object("inner", inner);
  REQUIRE(w.str() ==
          "{\"name\":\"bunny\",\"points\":18446744073709551615,"
          "\"offset\":-9223372036854775808,\"rmse\":0.5,\"ok\":true,\"bad\":false,"
          "\"none\":null,\"inner\":{\"n\":-3}}");
}

TEST_CASE("non-finite numbers become null", "[json]") {
  JsonObjectWriter w;
  w.add_number("a", std::numeric_limits<double>::infinity())
      .add_number("b", -std::numeric_limits<double>::infinity())
      .add_number("c", std::numeric_limits<double>::quiet_NaN());
  REQUIRE(w.str() == "{\"a\":null,\"b\":null,\"c\":null}");
}

TEST_CASE("numbers round-trip through their text", "[json]") {
  for (const double v : {0.1, 1.0 / 3.0, 2.0 / 3.0 * 1e-300, 6.02214076e23, -1.5e-7, 123456789.0,
                         std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
                         0.00025318877551020408, 0.0}) {
    const std::string text = json_number(v);
    INFO(text);
    REQUIRE(std::strtod(text.c_str(), nullptr) == v);
    // JSON has no leading '+', no bare '.', no "inf"/"nan".
    REQUIRE(text.find_first_not_of("0123456789+-.e") == std::string::npos);
    REQUIRE(text.front() != '.');
  }
  REQUIRE(json_number(0.1) == "0.1");
  REQUIRE(json_number(42.0) == "42");
}

TEST_CASE("strings and keys are escaped", "[json]") {
  REQUIRE(json_quote("plain") == "\"plain\"");
  REQUIRE(json_quote("a\"b\\c") == "\"a\\\"b\\\\c\"");
  REQUIRE(json_quote("line\nnext\ttab\r") == "\"line\\nnext\\ttab\\r\"");
  REQUIRE(json_quote(std::string("nul\0x\x1f", 6)) == "\"nul\\u0000x\\u001f\"");
  REQUIRE(json_quote("caf\xc3\xa9") == "\"caf\xc3\xa9\"");
  JsonObjectWriter w;
  w.add_string("path \"q\"", "C:\\data");
  REQUIRE(w.str() == "{\"path \\\"q\\\"\":\"C:\\\\data\"}");
}
