// AttributeTable's folded columns: a column whose values all repeat holds
// one value, reads back as if it held every copy, and unfolds exactly when
// a different value arrives or a caller asks for its bytes to write into.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "error/error.hpp"
#include "io/point_attributes.hpp"
#include "tests/io/io_test_support.hpp"

namespace sspc::io {
namespace {

using test::require_error;

AttributeTable two_fields() {
  return AttributeTable({make_attribute_field("classification", ScalarType::U8),
                         make_attribute_field("intensity", ScalarType::U16)});
}

std::vector<std::uint8_t> row(std::uint8_t cls, std::uint16_t intensity) {
  return {cls, static_cast<std::uint8_t>(intensity & 0xff), static_cast<std::uint8_t>(intensity >> 8)};
}

}  // namespace

TEST_CASE("attribute table: repeated values stay folded and read back per point", "[io][attributes]") {
  AttributeTable t = two_fields();
  t.fold_repeats();
  CHECK_FALSE(t.folded_value(0).has_value());  // no point yet
  for (std::uint16_t i = 0; i < 100; ++i) t.append_row(row(2, i).data());
  REQUIRE(t.size() == 100);
  REQUIRE(t.folded_value(0) == 2.0);
  CHECK_FALSE(t.folded_value(1).has_value());  // intensity varies: unfolded at the second point
  CHECK(t.column(1).size() == 200);  // unfolded: every value held
  for (std::size_t i = 0; i < 100; ++i) {
    CHECK(t.get(0, i) == 2.0);
    CHECK(t.get(1, i) == static_cast<double>(i));
  }
  std::uint8_t out[3];
  t.write_row(57, out);
  CHECK(std::vector<std::uint8_t>(out, out + 3) == row(2, 57));
  // The const view cannot hand out bytes it does not hold.
  const AttributeTable& view = t;
  try {
    (void)view.column(0);
    FAIL("a folded column gave out its bytes");
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::Internal);
  }
}

TEST_CASE("attribute table: a different value unfolds the copies before it", "[io][attributes]") {
  AttributeTable t = two_fields();
  t.fold_repeats();
  for (int i = 0; i < 10; ++i) t.append_row(row(6, 9).data());
  t.append_row(row(7, 9).data());
  CHECK_FALSE(t.folded_value(0).has_value());
  REQUIRE(t.folded_value(1) == 9.0);
  for (std::size_t i = 0; i < 10; ++i) CHECK(t.get(0, i) == 6.0);
  CHECK(t.get(0, 10) == 7.0);
  // Writing through set() or the mutable column unfolds too.
  t.set(1, 3, 4.0);
  CHECK_FALSE(t.folded_value(1).has_value());
  CHECK(t.get(1, 3) == 4.0);
  CHECK(t.get(1, 10) == 9.0);
  CHECK(t.column(1).size() == 22);
}

TEST_CASE("attribute table: appending and resizing keep every value", "[io][attributes]") {
  AttributeTable folded = two_fields();
  folded.fold_repeats();
  for (int i = 0; i < 4; ++i) folded.append_row(row(1, 300).data());
  AttributeTable plain = two_fields();
  for (int i = 0; i < 3; ++i) plain.append_row(row(1, static_cast<std::uint16_t>(i)).data());

  AttributeTable a = two_fields();
  a.fold_repeats();
  a.append_all(folded);
  REQUIRE(a.folded_value(0) == 1.0);
  a.append_all(plain);  // classification still repeats; intensity does not
  REQUIRE(a.size() == 7);
  CHECK(a.folded_value(0) == 1.0);
  CHECK_FALSE(a.folded_value(1).has_value());
  const std::vector<double> intensity = {300, 300, 300, 300, 0, 1, 2};
  for (std::size_t i = 0; i < 7; ++i) CHECK(a.get(1, i) == intensity[i]);

  AttributeTable b = two_fields();
  b.append(folded, 2);  // a plain table from a folded one
  CHECK(b.get(1, 0) == 300.0);

  // Growing gives zeros: a held 1 cannot stay folded, held zeros can.
  a.resize(9);
  CHECK_FALSE(a.folded_value(0).has_value());
  CHECK(a.get(0, 6) == 1.0);
  CHECK(a.get(0, 8) == 0.0);
  AttributeTable z = two_fields();
  z.fold_repeats();
  z.append_row(row(0, 0).data());
  z.resize(5);
  CHECK(z.folded_value(0) == 0.0);
  CHECK(z.get(1, 4) == 0.0);
  z.clear();
  z.resize(2);
  CHECK(z.folded_value(0) == 0.0);
}

TEST_CASE("attribute table: whole-column reads and writes see through a fold", "[io][attributes]") {
  AttributeTable t = two_fields();
  t.fold_repeats();
  for (int i = 0; i < 5; ++i) t.append_row(row(3, 40).data());
  CHECK(t.column_values(0, 4) == std::vector<double>{3, 3, 3, 3});
  t.set_column(0, std::vector<double>{1, 2, 3, 4, 5});
  CHECK_FALSE(t.folded_value(0).has_value());
  CHECK(t.get(0, 4) == 5.0);
  t.fill(1, 7.0);
  CHECK_FALSE(t.folded_value(1).has_value());
  CHECK(t.column_values(1, 5) == std::vector<double>{7, 7, 7, 7, 7});
}

TEST_CASE("attribute table: fill writes every point of every width", "[io][attributes]") {
  // Sizes around the doubling copies' runs: one point, an odd count, and
  // one past a power of two.
  for (const std::size_t points : {std::size_t{1}, std::size_t{3}, std::size_t{1025}}) {
    AttributeTable t({make_attribute_field("classification", ScalarType::U8),
                      make_attribute_field("intensity", ScalarType::U16),
                      make_attribute_field("gps_time", ScalarType::F64)});
    t.resize(points);
    t.fill(0, 5.0);
    t.fill(1, 65535.0);
    t.fill(2, 123456789.25);
    CHECK(t.column_values(0, points) == std::vector<double>(points, 5.0));
    CHECK(t.column_values(1, points) == std::vector<double>(points, 65535.0));
    CHECK(t.column_values(2, points) == std::vector<double>(points, 123456789.25));
  }
}

TEST_CASE("attribute table: values of a range and the largest magnitude, folded or not", "[io][attributes]") {
  AttributeTable t({make_attribute_field("scan_angle", ScalarType::I8),
                    make_attribute_field("gps_time", ScalarType::F64)});
  t.resize(6);
  t.set_column(0, std::vector<double>{3, -90, 4, 1, 0, 2});
  t.set_column(1, std::vector<double>{1.5, 2.5, -7.25, 0, 1, 2});
  CHECK(t.column_values(0, 1, 3) == std::vector<double>{-90, 4, 1});
  CHECK(t.column_values(1, 5, 1) == std::vector<double>{2});
  CHECK(t.column_values(1, 6, 0).empty());
  CHECK(t.largest_magnitude(0) == 90.0);
  CHECK(t.largest_magnitude(1) == 7.25);
  require_error([&] { (void)t.column_values(0, 4, 3); }, ErrorCode::Internal, "values 4..7");
  AttributeTable folded = two_fields();
  folded.fold_repeats();
  for (int i = 0; i < 3; ++i) folded.append_row(row(3, 40).data());
  CHECK(folded.column_values(0, 1, 2) == std::vector<double>{3, 3});
  CHECK(folded.largest_magnitude(0) == 3.0);
  CHECK(AttributeTable(std::vector<AttributeField>{make_attribute_field("intensity", ScalarType::U16)})
            .largest_magnitude(0) == 0.0);
}

}  // namespace sspc::io
