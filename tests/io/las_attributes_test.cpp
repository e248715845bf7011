// LAS point fields as attributes: every field of every point format read
// and written back, extra bytes under their descriptions, and the records
// of real files unchanged through a read and a write.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "io/byte_order.hpp"
#include "io/las_format.hpp"
#include "io/las_point_fields.hpp"
#include "io/las_reader.hpp"
#include "io/las_writer.hpp"
#include "io/point_format.hpp"
#include "tests/io/io_test_support.hpp"

namespace sspc::io {
namespace {

using test::read_bytes;
using test::require_error;
using test::TempDir;

// The point records of a LAS file, as bytes.
std::vector<std::uint8_t> point_records(const std::string& path) {
  const auto bytes = read_bytes(path);
  const LasHeader h = decode_las_header(bytes, path);
  const auto begin = bytes.begin() + h.point_data_offset;
  return {begin, begin + static_cast<std::ptrdiff_t>(h.point_count * h.record_length)};
}

// Reads `from` and writes it to `to` with its frame and attributes.
void copy_las(const std::string& from, const std::string& to) {
  auto reader = open_point_reader(from);
  PointWriterOptions options;
  options.metadata = &reader->metadata();
  options.attributes = reader->attribute_fields();
  auto writer = open_point_writer(to, options);
  PointBlock block;
  while (reader->read(block, 4096) > 0) writer->write(block);
  writer->commit();
}

// n points whose field f cycles through 0..limits[f] (0..7 without limits).
PointBlock attributed_points(const std::vector<AttributeField>& fields, std::size_t n,
                             const std::vector<double>& limits = {}) {
  PointBlock b;
  b.set_attribute_fields(fields);
  b.attributes.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    b.xyz.insert(b.xyz.end(), {100.0 + i, 200.0 + 0.5 * i, 10.0 + 0.25 * i});
    for (std::size_t f = 0; f < fields.size(); ++f) {
      const double hi = limits.empty() ? 7.0 : limits[f];
      b.attributes.set(f, i, std::fmod(static_cast<double>(i * (f + 3)), hi + 1));
    }
  }
  return b;
}

}  // namespace

TEST_CASE("las fields: every standard field of formats 0-10 comes back from its record bits", "[io][las][attributes]") {
  for (std::uint8_t format = 0; format <= 10; ++format) {
    INFO("point format " << int(format));
    const std::vector<LasFieldSlot> slots = las_standard_slots(format);
    std::vector<AttributeField> fields;
    std::vector<double> limits;
    for (const auto& s : slots) {
      fields.push_back(s.field);
      limits.push_back(s.bits ? (1u << s.bits) - 1 : std::min(scalar_max(s.field.type), 1000.0));
    }
    const PointBlock b = attributed_points(fields, 50, limits);
    std::vector<int> source(slots.size());
    for (std::size_t i = 0; i < source.size(); ++i) source[i] = static_cast<int>(i);
    const std::size_t stride = kLasRecordLength[format];
    std::vector<std::uint8_t> records(b.size() * stride, 0);
    REQUIRE_FALSE(write_las_slots(slots, source, b.attributes, 0, b.size(), records.data(), stride));
    AttributeTable back(fields);
    back.resize(b.size());
    read_las_slots(slots, records.data(), stride, b.size(), back);
    for (std::size_t f = 0; f < fields.size(); ++f) CHECK(std::ranges::equal(back.column(f), b.attributes.column(f)));
  }
}

TEST_CASE("las writer: attributes go in their fields, the rest in described extra bytes", "[io][las][attributes]") {
  TempDir dir("las-attributes");
  const std::vector<AttributeField> fields{make_attribute_field("intensity", ScalarType::U16),
                                           make_attribute_field("classification", ScalarType::U8),
                                           make_attribute_field("return_number", ScalarType::U8),
                                           make_attribute_field("gps_time", ScalarType::F64),
                                           make_attribute_field("red", ScalarType::U16),
                                           make_attribute_field("green", ScalarType::U16),
                                           make_attribute_field("blue", ScalarType::U16),
                                           make_attribute_field("Amplitude", ScalarType::F32)};
  PointBlock b = attributed_points(fields, 300);
  const std::string path = dir.file("a.las");
  {
    PointWriterOptions options;
    options.attributes = fields;
    auto writer = open_point_writer(path, options);
    writer->write(b);
    writer->commit();
  }
  const LasHeader h = decode_las_header(read_bytes(path), path);
  CHECK(h.frame.point_format == 3);  // GPS time and colour
  CHECK(h.record_length == 34 + 4);
  // LAS 1.2 counts returns 1 to 5.
  std::array<std::uint64_t, 15> expected{};
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto r = static_cast<std::size_t>(b.attributes.get(2, i));
    if (r >= 1 && r <= 5) ++expected[r - 1];
  }
  CHECK(h.count_by_return == expected);
  auto reader = open_las_reader(path);
  const PointBlock back = read_all(*reader);
  REQUIRE(back.size() == b.size());
  for (std::size_t f = 0; f < fields.size(); ++f) {
    INFO(fields[f].name);
    const auto at = back.attributes.find(fields[f].name);
    REQUIRE(at);
    CHECK(back.attributes.fields()[*at].type == fields[f].type);
    for (std::size_t i = 0; i < b.size(); ++i) CHECK(back.attributes.get(*at, i) == b.attributes.get(f, i));
  }
  // Fields no attribute filled read as zero.
  CHECK(back.attributes.get(*back.attributes.find("point_source_id"), 5) == 0);
}

TEST_CASE("las writer: a value its field cannot hold is refused", "[io][las][attributes]") {
  TempDir dir("las-attribute-range");
  const std::vector<AttributeField> fields{make_attribute_field("classification", ScalarType::U8)};
  PointBlock b = attributed_points(fields, 3);
  b.attributes.set(0, 2, 40);  // formats 0-5 have five bits of class
  PointWriterOptions options;
  options.attributes = fields;
  auto writer = open_point_writer(dir.file("c.las"), options);
  require_error([&] { writer->write(b); }, ErrorCode::LimitExceeded, "point 2: classification");
}

TEST_CASE("las writer: of several values that do not fit, the first point's is named", "[io][las][attributes]") {
  TempDir dir("las-attribute-first-misfit");
  const std::vector<AttributeField> fields{make_attribute_field("return_number", ScalarType::U8),
                                           make_attribute_field("classification", ScalarType::U8)};
  const auto refused = [&](const PointBlock& b, const std::string& name) {
    PointWriterOptions options;
    options.attributes = fields;
    auto writer = open_point_writer(dir.file(name), options);
    std::string message;
    try {
      writer->write(b);
    } catch (const Error& e) {
      message = e.what();
    }
    return message;
  };
  PointBlock b = attributed_points(fields, 6);
  b.attributes.set(0, 4, 9);   // three bits of return number: its slot comes first
  b.attributes.set(1, 2, 40);  // five bits of class, at an earlier point
  const std::string both = refused(b, "a.las");
  CHECK_THAT(both, Catch::Matchers::Contains("point 2: classification 40"));
  b.xyz[3 * 3] = std::numeric_limits<double>::quiet_NaN();  // after the class: still the class
  CHECK_THAT(refused(b, "b.las"), Catch::Matchers::Contains("point 2: classification 40"));
  b.xyz[3 * 2 + 1] = std::numeric_limits<double>::infinity();  // the same point: its coordinates first
  CHECK_THAT(refused(b, "c.las"), Catch::Matchers::Contains("point 2 axis 1"));
  b.attributes.set(1, 2, 1);
  b.xyz[3 * 2 + 1] = 0;
  b.xyz[3 * 3] = 0;
  CHECK_THAT(refused(b, "d.las"), Catch::Matchers::Contains("point 4: return_number 9"));
}

TEST_CASE("las writer: a block of many pieces is written and refused as point after point", "[io][las][attributes]") {
  // The records of a block are formatted in pieces of 16,384 points side by
  // side: the bounds and the first refused point are those of one pass.
  TempDir dir("las-attribute-pieces");
  const std::vector<AttributeField> fields{make_attribute_field("classification", ScalarType::U8)};
  const auto write = [&](const PointBlock& b, const std::string& name) {
    PointWriterOptions options;
    options.attributes = fields;
    auto writer = open_point_writer(dir.file(name), options);
    writer->write(b);
    writer->commit();
  };
  PointBlock b = attributed_points(fields, 50000);
  write(b, "whole.las");
  const LasHeader h = decode_las_header(read_bytes(dir.file("whole.las")), "whole.las");
  CHECK(h.point_count == 50000);
  CHECK(h.min[0] == Approx(100.0));
  CHECK(h.max[0] == Approx(100.0 + 49999));
  CHECK(h.max[2] == Approx(10.0 + 0.25 * 49999));
  auto back = open_point_reader(dir.file("whole.las"));
  PointBlock read;
  REQUIRE(back->read(read, 50000) == 50000);
  const auto cls = read.attributes.find("classification");
  REQUIRE(cls);
  for (std::size_t i = 0; i < read.size(); i += 997) REQUIRE(read.attributes.get(*cls, i) == b.attributes.get(0, i));
  b.attributes.set(0, 40000, 40);  // in the third piece
  b.xyz[3 * 45000] = std::numeric_limits<double>::quiet_NaN();
  require_error([&] { write(b, "a.las"); }, ErrorCode::LimitExceeded, "point 40000: classification 40");
  b.xyz[3 * 20000 + 2] = std::numeric_limits<double>::infinity();  // in the second piece
  require_error([&] { write(b, "b.las"); }, ErrorCode::InvalidArgument, "point 20000 axis 2");
}

TEST_CASE("las reader: a GPS time that is not a number is refused", "[io][las][attributes]") {
  TempDir dir("las-nan");
  const std::vector<AttributeField> fields{make_attribute_field("gps_time", ScalarType::F64)};
  PointBlock b = attributed_points(fields, 4);
  b.attributes.set(0, 1, std::numeric_limits<double>::quiet_NaN());
  const std::string path = dir.file("nan.las");
  PointWriterOptions options;
  options.attributes = fields;
  auto writer = open_point_writer(path, options);
  writer->write(b);
  writer->commit();
  auto reader = open_las_reader(path);
  PointBlock got;
  require_error([&] { reader->read(got, 10); }, ErrorCode::Corrupted, "point 1: attribute \"gps_time\"");
}

TEST_CASE("las extra bytes: descriptors past the record, and names the standard fields have", "[io][las][attributes]") {
  std::vector<std::uint8_t> d(192, 0);
  d[2] = 6;  // int32
  const std::string name = "Intensity";
  std::copy(name.begin(), name.end(), d.begin() + 4);
  const auto standard = las_standard_slots(3);
  require_error([&] { las_extra_slots(d, 34, 36, standard, "x.las"); }, ErrorCode::Corrupted, "past the record length");
  const auto slots = las_extra_slots(d, 34, 40, standard, "x.las");
  REQUIRE(slots.size() == 3);  // the int32, then two undocumented bytes
  CHECK(slots[0].field.name == "extra_intensity");
  CHECK(slots[0].field.type == ScalarType::I32);
  CHECK(slots[1].field.name == "extra_38");
  d[2] = 23;  // three uint16, the deprecated array form
  const auto array = las_extra_slots(d, 34, 40, standard, "x.las");
  REQUIRE(array.size() == 3);
  CHECK(array[2].field.name == "intensity_2");
  CHECK(array[2].offset == 38);
}

TEST_CASE("las: the point records of the shared files are unchanged through a read and a write", "[io][las][data]") {
  const std::string dir_path = std::string(SSPC_SHARED_DATA) + "/las";
  if (!std::filesystem::exists(dir_path)) {
    WARN("skipped: " << dir_path << " is absent");
    return;
  }
  TempDir dir("las-records");
  for (const char* name : {"autzen_trim.las", "autzen_trim_7.las", "lone-star.las", "simple.las", "test1_4.las",
                           "extrabytes.las", "1.2-with-color.las"}) {
    INFO(name);
    const std::string from = dir_path + "/" + name;
    const std::string to = dir.file(name);
    copy_las(from, to);
    const LasHeader a = decode_las_header(read_bytes(from), from);
    const LasHeader b = decode_las_header(read_bytes(to), to);
    CHECK(a.frame.point_format == b.frame.point_format);
    CHECK(a.record_length == b.record_length);
    CHECK(a.count_by_return == b.count_by_return);
    CHECK(point_records(from) == point_records(to));
  }
}

}  // namespace sspc::io
