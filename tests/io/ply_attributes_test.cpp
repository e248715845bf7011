// PLY attributes: every scalar vertex property but the coordinates and
// normals is read as an attribute of its own type under its canonical name,
// in all three encodings and through the list walker; duplicates and NaN are
// refused; the writer gives every type back; the real KITTI frame with its
// reflectance reads as "intensity".
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "io/byte_order.hpp"
#include "io/ply_reader.hpp"
#include "io/ply_writer.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

using test::read_bytes;
using test::require_error;
using test::TempDir;
using test::to_bytes;

using Body = test::PlyBody;

std::string binary_header(bool big, int count, const std::string& properties) {
  return std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
         " 1.0\nelement vertex " + std::to_string(count) + "\n" + properties + "end_header\n";
}

// Stores v in its field's type as it is, so extremes stay extremes.
void set_exact(AttributeTable& t, std::size_t field, std::size_t row, double v) {
  std::uint8_t* p = t.column(field).data() + row * scalar_size(t.fields()[field].type);
  switch (t.fields()[field].type) {
    case ScalarType::U8: store_le<std::uint8_t>(p, static_cast<std::uint8_t>(v)); break;
    case ScalarType::I8: store_le<std::int8_t>(p, static_cast<std::int8_t>(v)); break;
    case ScalarType::U16: store_le<std::uint16_t>(p, static_cast<std::uint16_t>(v)); break;
    case ScalarType::I16: store_le<std::int16_t>(p, static_cast<std::int16_t>(v)); break;
    case ScalarType::U32: store_le<std::uint32_t>(p, static_cast<std::uint32_t>(v)); break;
    case ScalarType::I32: store_le<std::int32_t>(p, static_cast<std::int32_t>(v)); break;
    case ScalarType::U64: store_le<std::uint64_t>(p, static_cast<std::uint64_t>(v)); break;
    case ScalarType::I64: store_le<std::int64_t>(p, static_cast<std::int64_t>(v)); break;
    case ScalarType::F32: store_le<float>(p, static_cast<float>(v)); break;
    case ScalarType::F64: store_le<double>(p, v); break;
  }
}

std::vector<std::string> names_of(const std::vector<AttributeField>& fields) {
  std::vector<std::string> names;
  for (const AttributeField& f : fields) names.push_back(f.name);
  return names;
}

// PDAL, CloudCompare and plain spellings in one record.
const char* kSpelledProperties =
    "property float x\nproperty float y\nproperty float z\n"
    "property ushort Intensity\n"           // PDAL
    "property uchar diffuse_red\n"          // PLY material colour
    "property uchar green\nproperty uchar blue\n"
    "property double GpsTime\n"             // PDAL
    "property char ReturnNumber\n"          // PDAL
    "property int scalar_Classification\n"  // CloudCompare
    "property uint point_source_id\n"
    "property short scan_angle\n"
    "property float scalar_Deviation\n";   // CloudCompare

}  // namespace

TEST_CASE("ply attributes: PDAL and CloudCompare spellings read as canonical names",
          "[io][ply][attributes]") {
  const std::string properties = kSpelledProperties;
  const bool big = GENERATE(false, true);
  Body body(big);
  for (int i = 0; i < 2; ++i) {
    body.put(1.0f + i).put(2.0f).put(3.0f);
    body.put<std::uint16_t>(i ? 65535 : 0).put<std::uint8_t>(i ? 255 : 1).put<std::uint8_t>(2);
    body.put<std::uint8_t>(3).put(i ? 1e9 + 0.125 : -0.5).put<std::int8_t>(i ? -128 : 127);
    body.put<std::int32_t>(i ? std::numeric_limits<std::int32_t>::min() : 7);
    body.put<std::uint32_t>(i ? 4294967295u : 0).put<std::int16_t>(i ? -32768 : 90);
    body.put(i ? 0.1f : -3.5f);
  }
  auto reader = open_ply_reader_from_bytes(body.after(binary_header(big, 2, properties)), "t.ply");
  const auto& fields = reader->attribute_fields();
  CHECK(names_of(fields) == std::vector<std::string>{"intensity", "red", "green", "blue",
                                                     "gps_time", "return_number", "classification",
                                                     "point_source_id", "scan_angle", "deviation"});
  const std::vector<ScalarType> types{ScalarType::U16, ScalarType::U8,  ScalarType::U8,
                                      ScalarType::U8,  ScalarType::F64, ScalarType::I8,
                                      ScalarType::I32, ScalarType::U32, ScalarType::I16,
                                      ScalarType::F32};
  for (std::size_t j = 0; j < fields.size(); ++j) CHECK(fields[j].type == types[j]);
  CHECK(fields[0].kind == AttributeKind::Continuous);
  CHECK(fields[6].kind == AttributeKind::Categorical);
  CHECK(reader->dropped_fields().empty());
  const PointBlock p = read_all(*reader);
  REQUIRE(p.attributes.size() == 2);
  CHECK(p.xyz == std::vector<double>{1, 2, 3, 2, 2, 3});
  const std::vector<double> second{65535, 255, 2, 3, 1e9 + 0.125, -128, -2147483648.0,
                                   4294967295.0, -32768, static_cast<double>(0.1f)};
  const std::vector<double> first{0, 1, 2, 3, -0.5, 127, 7, 0, 90, -3.5};
  for (std::size_t j = 0; j < fields.size(); ++j) {
    CAPTURE(fields[j].name);
    CHECK(p.attributes.get(j, 0) == first[j]);
    CHECK(p.attributes.get(j, 1) == second[j]);
  }
}

TEST_CASE("ply attributes: two properties with one canonical name are refused",
          "[io][ply][attributes]") {
  const auto refused = [](const std::string& a, const std::string& b) {
    const std::string h = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                          "property float y\nproperty float z\nproperty float " + a +
                          "\nproperty float " + b + "\nend_header\n1 2 3 4 5\n";
    require_error([&] { open_ply_reader_from_bytes(to_bytes(h), "dup.ply"); },
                  ErrorCode::Corrupted, "dup.ply: vertex properties '" + a + "' and '" + b);
  };
  refused("intensity", "Intensity");
  refused("red", "diffuse_red");
  refused("scalar_Intensity", "reflectance");
  refused("GpsTime", "gps_time");
}

TEST_CASE("ply attributes: list properties are skipped and reported",
          "[io][ply][attributes]") {
  for (const char* format : {"binary_little_endian", "binary_big_endian", "ascii"}) {
    CAPTURE(format);
    const bool big = std::string(format) == "binary_big_endian";
    const std::string h = std::string("ply\nformat ") + format +
                          " 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                          "property float z\nproperty list uchar int foo\n"
                          "property ushort intensity\nproperty float nx\nend_header\n";
    std::vector<std::uint8_t> bytes;
    if (std::string(format) == "ascii") {
      bytes = to_bytes(h + "1 2 3 2 7 8 100 0.5\n4 5 6 0 65535 -0.5\n");
    } else {
      Body body(big);
      body.put(1.0f).put(2.0f).put(3.0f).put<std::uint8_t>(2).put<std::int32_t>(7);
      body.put<std::int32_t>(8).put<std::uint16_t>(100).put(0.5f);
      body.put(4.0f).put(5.0f).put(6.0f).put<std::uint8_t>(0).put<std::uint16_t>(65535);
      body.put(-0.5f);
      bytes = body.after(h);
    }
    auto reader = open_ply_reader_from_bytes(bytes, "lists.ply");
    CHECK(reader->dropped_fields() ==
          std::vector<std::string>{"vertex property 'foo' (a list)",
                                   "vertex property 'nx' (normals need all of nx, ny and nz)"});
    REQUIRE(names_of(reader->attribute_fields()) == std::vector<std::string>{"intensity"});
    const PointBlock p = read_all(*reader);
    CHECK(p.xyz == std::vector<double>{1, 2, 3, 4, 5, 6});
    CHECK(p.attributes.get(0, 0) == 100);
    CHECK(p.attributes.get(0, 1) == 65535);
  }
}

TEST_CASE("ply attributes: NaN and infinity are refused, naming the file and vertex",
          "[io][ply][attributes]") {
  const double bad = GENERATE(std::numeric_limits<double>::quiet_NaN(),
                              std::numeric_limits<double>::infinity());
  const std::string props = "property float x\nproperty float y\nproperty float z\n"
                            "property double gps_time\n";
  SECTION("binary, both byte orders, with and without a list") {
    for (bool big : {false, true}) {
      for (bool list : {false, true}) {
        CAPTURE(big, list);
        Body body(big);
        for (int i = 0; i < 3; ++i) {
          body.put(1.0f).put(2.0f).put(3.0f).put(i == 1 ? bad : 5.0);
          if (list) body.put<std::uint8_t>(0);
        }
        const std::string h =
            binary_header(big, 3, props + (list ? "property list uchar int l\n" : ""));
        require_error([&] { read_all(*open_ply_reader_from_bytes(body.after(h), "nan.ply")); },
                      ErrorCode::Corrupted, "nan.ply: vertex 1: attribute \"gps_time\"");
      }
    }
  }
  SECTION("ascii") {
    const std::string h = "ply\nformat ascii 1.0\nelement vertex 2\n" + props + "end_header\n";
    const std::string text = std::isnan(bad) ? "nan" : "inf";
    require_error([&] { read_all(*open_ply_reader_from_bytes(to_bytes(h + "1 2 3 4\n1 2 3 " + text + "\n"), "nan.ply")); },
                  ErrorCode::Corrupted, "nan.ply: line 10: vertex 1");
  }
  SECTION("a point without a position gives 0 instead") {
    Body body(false);
    body.put(std::numeric_limits<float>::quiet_NaN()).put(2.0f).put(3.0f).put(bad);
    body.put(1.0f).put(2.0f).put(3.0f).put(6.0);
    const PointBlock p =
        read_all(*open_ply_reader_from_bytes(body.after(binary_header(false, 2, props)), "n.ply"));
    CHECK(p.attributes.get(0, 0) == 0);
    CHECK(p.attributes.get(0, 1) == 6);
  }
}

TEST_CASE("ply attributes: ascii integers must be whole and in range", "[io][ply][attributes]") {
  const auto read = [](const std::string& value) {
    const std::string h = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                          "property float y\nproperty float z\nproperty uchar classification\n"
                          "end_header\n1 2 3 " + value + "\n";
    return read_all(*open_ply_reader_from_bytes(to_bytes(h), "i.ply"));
  };
  CHECK(read("255").attributes.get(0, 0) == 255);
  CHECK(read("7.0").attributes.get(0, 0) == 7);
  CHECK(read("255.0").attributes.get(0, 0) == 255);
  CHECK(read("+3").attributes.get(0, 0) == 3);
  require_error([&] { read("2.5"); }, ErrorCode::Corrupted, "is not a whole number");
  require_error([&] { read("256"); }, ErrorCode::Corrupted, "outside the range of uint8");
  require_error([&] { read("-1"); }, ErrorCode::Corrupted, "outside the range");
  require_error([&] { read("abc"); }, ErrorCode::Corrupted, "\"abc\" is not a number");
}

TEST_CASE("ply writer: every attribute type round trips in every encoding",
          "[io][ply][attributes]") {
  TempDir dir("ply-attributes");
  const std::vector<AttributeField> fields{
      make_attribute_field("intensity", ScalarType::U16), make_attribute_field("red", ScalarType::U8),
      make_attribute_field("flag", ScalarType::I8),       make_attribute_field("angle", ScalarType::I16),
      make_attribute_field("id", ScalarType::U32),        make_attribute_field("delta", ScalarType::I32),
      make_attribute_field("range", ScalarType::F32),     make_attribute_field("gps_time", ScalarType::F64),
      make_attribute_field("serial", ScalarType::U64),    make_attribute_field("offset", ScalarType::I64)};
  PointBlock block;
  block.set_attribute_fields(fields);
  const std::size_t n = 40;
  for (std::size_t i = 0; i < n; ++i) {
    block.xyz.insert(block.xyz.end(), {0.5 * i, -1.0 * i, 2.0});
    block.normals.insert(block.normals.end(), {0.0f, 0.0f, 1.0f});
  }
  block.attributes.resize(n);
  const double extremes[10][2] = {{0, 65535},       {0, 255},
                                  {-128, 127},      {-32768, 32767},
                                  {0, 4294967295.0}, {-2147483648.0, 2147483647.0},
                                  {-3.4e38, 1e-40}, {-1e300, 1.0 / 3},
                                  {0, 9007199254740992.0}, {-9007199254740992.0, 12345}};
  for (std::size_t j = 0; j < fields.size(); ++j) {
    for (std::size_t i = 0; i < n; ++i) {
      const double v = i < 2 ? extremes[j][i] : static_cast<double>((i * 37 + j) % 100);
      set_exact(block.attributes, j, i, v);
    }
  }
  for (PlyEncoding encoding : {PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian,
                               PlyEncoding::Ascii}) {
    for (bool normals : {false, true}) {
      CAPTURE(static_cast<int>(encoding), normals);
      const std::string path = dir.file("a.ply");
      PlyWriterOptions options;
      options.encoding = encoding;
      options.write_normals = normals;
      options.attributes = fields;
      {
        PlyWriter writer(path, std::nullopt, options);
        writer.write(block);
        writer.commit();
      }
      const std::vector<std::uint8_t> bytes = read_bytes(path);
      const std::string text(bytes.begin(), bytes.end());
      CHECK(text.find("property ushort intensity\nproperty uchar red\nproperty char flag\n"
                      "property short angle\nproperty uint id\nproperty int delta\n"
                      "property float range\nproperty double gps_time\n"
                      "property double serial\nproperty double offset\nend_header\n") !=
            std::string::npos);
      auto reader = open_ply_reader(path);
      const auto& got = reader->attribute_fields();
      REQUIRE(got.size() == fields.size());
      const PointBlock back = read_all(*reader);
      REQUIRE(back.size() == n);
      CHECK(back.has_normals() == normals);
      for (std::size_t j = 0; j < fields.size(); ++j) {
        CAPTURE(fields[j].name);
        CHECK(got[j].name == fields[j].name);
        // PLY has no 64-bit integers: those come back as double.
        const bool wide = fields[j].type == ScalarType::U64 || fields[j].type == ScalarType::I64;
        CHECK(got[j].type == (wide ? ScalarType::F64 : fields[j].type));
        for (std::size_t i = 0; i < n; ++i) CHECK(back.attributes.get(j, i) == block.attributes.get(j, i));
      }
    }
  }
}

TEST_CASE("ply writer: a block without the attributes asked for is refused",
          "[io][ply][attributes]") {
  TempDir dir("ply-attributes-refused");
  PlyWriterOptions options;
  options.attributes = {make_attribute_field("intensity", ScalarType::U16)};
  PlyWriter writer(dir.file("r.ply"), std::nullopt, options);
  PointBlock block;
  block.xyz = {1, 2, 3};
  require_error([&] { writer.write(block); }, ErrorCode::InvalidArgument, "attributes differ");
  PlyWriterOptions twice;
  twice.attributes = {make_attribute_field("a", ScalarType::U8), make_attribute_field("a", ScalarType::U8)};
  require_error([&] { PlyWriter(dir.file("t.ply"), std::nullopt, twice); },
                ErrorCode::InvalidArgument, "two attributes are named \"a\"");
}

TEST_CASE("the real KITTI frame reads its reflectance as intensity",
          "[io][ply][attributes][data]") {
  const std::string path = std::string(SSPC_SHARED_DATA) + "/las/kitti-000000-intensity.ply";
  if (!std::filesystem::exists(path)) {
    WARN("skipped: " << path << " is absent");
    return;
  }
  auto reader = open_ply_reader(path);
  CHECK(reader->point_count() == 124668);
  REQUIRE(reader->attribute_fields().size() == 1);
  CHECK(reader->attribute_fields()[0].name == "intensity");
  CHECK(reader->attribute_fields()[0].type == ScalarType::F32);
  CHECK(reader->dropped_fields().empty());
  const PointBlock p = read_all(*reader);
  REQUIRE(p.attributes.size() == 124668);
  // HDL-64E reflectance is in [0, 1], and not all alike.
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = std::min(lo, p.attributes.get(0, i));
    hi = std::max(hi, p.attributes.get(0, i));
  }
  CHECK(lo >= 0);
  CHECK(hi <= 1);
  CHECK(hi > lo);
}

}  // namespace sspc::io
