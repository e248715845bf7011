// The attribute section of a tile frame: its head read alone (what `sspc
// info` reads) gives the streams the whole section gives, and refuses what
// the whole parse refuses.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "io/attribute_blob.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

std::vector<StoredAttribute> stored() {
  std::vector<StoredAttribute> a(3);
  a[0].field = make_attribute_field("intensity", ScalarType::U16);
  a[0].step = 1;
  a[0].adaptive = true;
  a[1].field = make_attribute_field("classification", ScalarType::U8);
  a[2].field = make_attribute_field("gps_time", ScalarType::F64);
  a[2].step = 1e-6;
  return a;
}

}  // namespace

TEST_CASE("an attribute section head gives the streams the whole section gives", "[io][attributes]") {
  const std::vector<std::uint8_t> section =
      encode_attribute_section({{0, 3, {1, 2, 3}}, {1, 0, {4}}, {2, 0, {5, 6, 7, 8, 9}}});
  const auto whole = parse_attribute_section(section, stored(), "t");
  const std::vector<std::uint8_t> head(section.begin(), section.begin() + 2 + 7 * 3);
  const auto entries = parse_attribute_section_head(head, section.size(), stored(), "t");
  REQUIRE(entries.size() == whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) {
    CHECK(entries[i].attribute == whole[i].attribute);
    CHECK(entries[i].step_exponent == whole[i].step_exponent);
    CHECK(entries[i].size == whole[i].bytes.size());
  }
  test::require_error([&] { parse_attribute_section_head(head, section.size() - 1, stored(), "t"); },
                      ErrorCode::Truncated, "streams of");
  test::require_error([&] { parse_attribute_section_head(head, section.size() + 1, stored(), "t"); },
                      ErrorCode::Corrupted, "streams of");
  // A step exponent on an attribute that is not adaptive.
  const auto bad = encode_attribute_section({{1, 2, {4}}});
  test::require_error([&] { parse_attribute_section_head(bad, bad.size(), stored(), "t"); }, ErrorCode::Corrupted,
                      "step exponent");
}

}  // namespace sspc::io
