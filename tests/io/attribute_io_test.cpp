// Attributes in PCD and XYZ/CSV, and through open_point_writer for PLY, PCD
// and XYZ: PCL's packed rgb and rgba, every PCD type with exact 64-bit
// values, multi-valued fields reported as dropped, header names as
// attributes in text, exact text values, and duplicate names and NaN refused
// with their codes.
#include <cmath>
#include <cstring>
#include <limits>

#include "io/byte_order.hpp"
#include "io/pcd_reader.hpp"
#include "io/pcd_writer.hpp"
#include "io/point_format.hpp"
#include "io/point_writer.hpp"
#include "io/xyz_reader.hpp"
#include "io/xyz_writer.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

using test::read_bytes;
using test::require_error;
using test::TempDir;
using test::to_bytes;

std::vector<std::string> names_of(const std::vector<AttributeField>& fields) {
  std::vector<std::string> names;
  for (const AttributeField& f : fields) names.push_back(f.name);
  return names;
}

std::string text_of(const std::string& path) {
  const std::vector<std::uint8_t> bytes = read_bytes(path);
  return {bytes.begin(), bytes.end()};
}

template <class T>
void put(std::vector<std::uint8_t>& out, T value) {
  std::uint8_t b[sizeof(T)];
  store_le<T>(b, value);
  out.insert(out.end(), b, b + sizeof(T));
}

// A block of n points with every field of `fields`, values varied by row.
PointBlock block_with(const std::vector<AttributeField>& fields, std::size_t n) {
  PointBlock b;
  b.set_attribute_fields(fields);
  for (std::size_t i = 0; i < n; ++i) b.xyz.insert(b.xyz.end(), {0.25 * i, 1.0, -2.0 * i});
  b.attributes.resize(n);
  for (std::size_t j = 0; j < fields.size(); ++j) {
    for (std::size_t i = 0; i < n; ++i) {
      const double v = static_cast<double>((i * 53 + j * 7) % 200);
      b.attributes.set(j, i, is_integer(fields[j].type) ? v : v / 8 - 3.1);
    }
  }
  return b;
}

const char* kPcdHead = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";

}  // namespace

TEST_CASE("pcd attributes: PCL's packed rgb, intensity and descriptors", "[io][pcd][attributes]") {
  // PointXYZRGB with alpha 255 (the float is a NaN) and one without alpha.
  const std::uint32_t colours[2] = {0xFF102030u, 0x00FFFEFDu};
  SECTION("binary") {
    std::vector<std::uint8_t> bytes = to_bytes(
        std::string(kPcdHead) +
        "FIELDS x y z intensity rgb fpfh _\nSIZE 4 4 4 4 4 4 1\nTYPE F F F F F F U\n"
        "COUNT 1 1 1 1 1 3 2\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n"
        "DATA binary\n");
    for (int i = 0; i < 2; ++i) {
      put(bytes, 1.0f * i);
      put(bytes, 2.0f);
      put(bytes, 3.0f);
      put(bytes, 0.5f + i);
      put(bytes, colours[i]);  // the bits of PCL's float rgb
      for (int k = 0; k < 3; ++k) put(bytes, 9.0f);
      put<std::uint16_t>(bytes, 0);
    }
    auto reader = open_pcd_reader_from_bytes(bytes, "c.pcd");
    CHECK(names_of(reader->attribute_fields()) ==
          std::vector<std::string>{"intensity", "red", "green", "blue"});
    CHECK(reader->attribute_fields()[0].type == ScalarType::F32);
    CHECK(reader->attribute_fields()[1].type == ScalarType::U8);
    CHECK(reader->dropped_fields() == std::vector<std::string>{"field 'fpfh' (3 values)"});
    const PointBlock p = read_all(*reader);
    CHECK(p.xyz == std::vector<double>{0, 2, 3, 1, 2, 3});
    const double want[2][4] = {{0.5, 0x10, 0x20, 0x30}, {1.5, 0xFF, 0xFE, 0xFD}};
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 4; ++j) CHECK(p.attributes.get(j, i) == want[i][j]);
    }
  }
  SECTION("ascii: rgb as PCL writes it (the bits as an integer) or as the float") {
    const std::string text = std::string(kPcdHead) +
                             "FIELDS x y z rgba label\nSIZE 4 4 4 4 4\nTYPE F F F U U\n"
                             "WIDTH 2\nPOINTS 2\nDATA ascii\n"
                             "1 2 3 4279246896 5\n4 5 6 2.3509524e-38 6\n";
    auto reader = open_pcd_reader_from_bytes(to_bytes(text), "c.pcd");
    CHECK(names_of(reader->attribute_fields()) ==
          std::vector<std::string>{"red", "green", "blue", "alpha", "classification"});
    const PointBlock p = read_all(*reader);
    // 2.3509524e-38 is the float with the bits 0x00FFFEFD.
    const double want[2][5] = {{0x10, 0x20, 0x30, 0xFF, 5}, {0xFF, 0xFE, 0xFD, 0, 6}};
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 5; ++j) CHECK(p.attributes.get(j, i) == want[i][j]);
    }
  }
}

TEST_CASE("pcd attributes: every type round trips exactly, 64-bit values too",
          "[io][pcd][attributes]") {
  TempDir dir("pcd-attributes");
  std::vector<AttributeField> fields;
  for (ScalarType t : {ScalarType::U8, ScalarType::I8, ScalarType::U16, ScalarType::I16,
                       ScalarType::U32, ScalarType::I32, ScalarType::U64, ScalarType::I64,
                       ScalarType::F32, ScalarType::F64}) {
    fields.push_back(make_attribute_field(std::string("v_") + scalar_type_name(t), t));
  }
  PointBlock block = block_with(fields, 30);
  // Beyond 2^53, where a double would round.
  store_le<std::uint64_t>(block.attributes.column(6).data(), 18446744073709551615ull);
  store_le<std::int64_t>(block.attributes.column(7).data(), std::numeric_limits<std::int64_t>::min());
  store_le<std::int64_t>(block.attributes.column(7).data() + 8, 9007199254740993ll);
  for (bool ascii : {false, true}) {
    CAPTURE(ascii);
    const std::string path = dir.file("t.pcd");
    {
      PcdWriter writer(path, {ascii, false, false, std::nullopt, fields});
      writer.write(block);
      writer.commit();
    }
    const std::string text = text_of(path);
    CHECK(text.find("SIZE 4 4 4 1 1 2 2 4 4 8 8 4 8\nTYPE F F F U I U I U I U I F F\n") !=
          std::string::npos);
    auto reader = open_pcd_reader(path);
    CHECK(reader->attribute_fields() == fields);
    const PointBlock back = read_all(*reader);
    for (std::size_t j = 0; j < fields.size(); ++j) {
      CAPTURE(fields[j].name);
      CHECK(std::equal(back.attributes.column(j).begin(), back.attributes.column(j).end(),
                       block.attributes.column(j).begin(), block.attributes.column(j).end()));
    }
  }
}

TEST_CASE("pcd writer packs uint8 red green blue into rgb as PCL does", "[io][pcd][attributes]") {
  TempDir dir("pcd-rgb");
  const bool alpha = GENERATE(false, true);
  std::vector<AttributeField> fields{make_attribute_field("intensity", ScalarType::F32),
                                     make_attribute_field("red", ScalarType::U8),
                                     make_attribute_field("green", ScalarType::U8),
                                     make_attribute_field("blue", ScalarType::U8)};
  if (alpha) fields.push_back(make_attribute_field("alpha", ScalarType::U8));
  const PointBlock block = block_with(fields, 20);
  for (bool ascii : {false, true}) {
    CAPTURE(alpha, ascii);
    const std::string path = dir.file("rgb.pcd");
    {
      PcdWriter writer(path, {ascii, false, false, 20, fields});
      writer.write(block);
      writer.commit();
    }
    const std::string text = text_of(path);
    CHECK(text.find(alpha ? "FIELDS x y z intensity rgba\nSIZE 4 4 4 4 4\nTYPE F F F F U\n"
                          : "FIELDS x y z intensity rgb\nSIZE 4 4 4 4 4\nTYPE F F F F F\n") !=
          std::string::npos);
    auto reader = open_pcd_reader(path);
    CHECK(reader->attribute_fields() == fields);
    const PointBlock back = read_all(*reader);
    for (std::size_t j = 0; j < fields.size(); ++j) {
      for (std::size_t i = 0; i < 20; ++i) CHECK(back.attributes.get(j, i) == block.attributes.get(j, i));
    }
  }
  // 16-bit colour (LAS) is not PCL's rgb: three fields of their own.
  const std::vector<AttributeField> wide{make_attribute_field("red", ScalarType::U16),
                                         make_attribute_field("green", ScalarType::U16),
                                         make_attribute_field("blue", ScalarType::U16)};
  const std::string path = dir.file("wide.pcd");
  {
    PcdWriter writer(path, {false, false, false, std::nullopt, wide});
    writer.write(block_with(wide, 3));
    writer.commit();
  }
  CHECK(text_of(path).find("FIELDS x y z red green blue\nSIZE 4 4 4 2 2 2\n") != std::string::npos);
  CHECK(open_pcd_reader(path)->attribute_fields() == wide);
}

TEST_CASE("pcd attributes: duplicates and NaN are refused", "[io][pcd][attributes]") {
  const std::string dup = std::string(kPcdHead) +
                          "FIELDS x y z intensity Intensity\nSIZE 4 4 4 4 4\nTYPE F F F F F\n"
                          "WIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3 4 5\n";
  require_error([&] { open_pcd_reader_from_bytes(to_bytes(dup), "d.pcd"); },
                ErrorCode::Corrupted, "d.pcd: fields 'intensity' and 'Intensity'");
  const std::string both = std::string(kPcdHead) +
                           "FIELDS x y z rgb red\nSIZE 4 4 4 4 1\nTYPE F F F F U\n"
                           "WIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3 0 5\n";
  require_error([&] { open_pcd_reader_from_bytes(to_bytes(both), "d.pcd"); },
                ErrorCode::Corrupted, "\"red\"");
  const std::string nan_text = std::string(kPcdHead) +
                               "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
                               "WIDTH 3\nPOINTS 3\nDATA ascii\n1 2 3 4\n1 2 3 nan\nnan 2 3 nan\n";
  require_error([&] { read_all(*open_pcd_reader_from_bytes(to_bytes(nan_text), "n.pcd")); },
                ErrorCode::Corrupted, "n.pcd: line 10: point 1: attribute \"intensity\"");
  std::vector<std::uint8_t> bytes = to_bytes(std::string(kPcdHead) +
                                             "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
                                             "WIDTH 2\nPOINTS 2\nDATA binary\n");
  for (float v : {1.0f, 2.0f, 3.0f, 4.0f, 1.0f, 2.0f, 3.0f, std::numeric_limits<float>::infinity()}) {
    put(bytes, v);
  }
  require_error([&] { read_all(*open_pcd_reader_from_bytes(bytes, "n.pcd")); },
                ErrorCode::Corrupted, "n.pcd: point 1: attribute \"intensity\"");
}

TEST_CASE("xyz attributes come from the header line, typed by name", "[io][xyz][attributes]") {
  const std::string text =
      "X,Y,Z,Intensity,Classification,GpsTime,scalar_Return_Number,\n"
      "1,2,3,0.5,2,1000.25,1,\n4,5,6,17,6,-3,2,\n";
  auto reader = open_xyz_reader_from_bytes(to_bytes(text), "a.csv");
  const auto& fields = reader->attribute_fields();
  CHECK(names_of(fields) ==
        std::vector<std::string>{"intensity", "classification", "gps_time", "return_number"});
  CHECK(fields[0].type == ScalarType::F64);
  CHECK(fields[1].type == ScalarType::I32);
  CHECK(fields[2].type == ScalarType::F64);
  CHECK(fields[3].type == ScalarType::I32);
  const PointBlock p = read_all(*reader);
  const double want[2][4] = {{0.5, 2, 1000.25, 1}, {17, 6, -3, 2}};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 4; ++j) CHECK(p.attributes.get(j, i) == want[i][j]);
  }
  // CloudCompare's comment header names them too.
  auto cc = open_xyz_reader_from_bytes(to_bytes("//X,Y,Z,R,G,B\n1,2,3,10,20,30\n"), "cc.txt");
  CHECK(names_of(cc->attribute_fields()) == std::vector<std::string>{"red", "green", "blue"});
  // A text column (point names) is no attribute.
  auto named = open_xyz_reader_from_bytes(to_bytes("id;z;y;x;i\np1;3;2;1;7\n"), "n.txt");
  CHECK(names_of(named->attribute_fields()) == std::vector<std::string>{"intensity"});
  CHECK(named->dropped_fields() ==
        std::vector<std::string>{"column 'id' (not a number on the first data line)"});
  CHECK(read_all(*named).xyz == std::vector<double>{1, 2, 3});
  // No header, or columns given: no attributes.
  CHECK(open_xyz_reader_from_bytes(to_bytes("1 2 3 4 5\n"), "n.xyz")->attribute_fields().empty());
  CHECK(open_xyz_reader_from_bytes(to_bytes("x y z i\n1 2 3 4\n"), "n.xyz", {0, 1, 2})
            ->attribute_fields()
            .empty());
}

TEST_CASE("xyz attributes: errors by code", "[io][xyz][attributes]") {
  require_error([&] { open_xyz_reader_from_bytes(to_bytes("x y z intensity Intensity\n1 2 3 4 5\n"), "d.xyz"); },
                ErrorCode::Corrupted, "d.xyz: columns 'intensity' and 'Intensity'");
  require_error([&] { read_all(*open_xyz_reader_from_bytes(to_bytes("x y z classification\n1 2 3 2.5\n"), "c.xyz")); },
                ErrorCode::Corrupted, "c.xyz: line 2: \"2.5\" is not a whole number");
  require_error([&] { read_all(*open_xyz_reader_from_bytes(to_bytes("x y z t\n1 2 3 nan\n"), "c.xyz")); },
                ErrorCode::Corrupted, "c.xyz: line 2: attribute \"t\" is not a finite number");
  require_error([&] { read_all(*open_xyz_reader_from_bytes(to_bytes("x y z t\n1 2 3 4\n1 2 3\n"), "c.xyz")); },
                ErrorCode::Corrupted, "c.xyz: line 3: 3 columns, column 3 (t) is needed");
  require_error([&] { read_all(*open_xyz_reader_from_bytes(to_bytes("x y z t\n1 2 3 4\n1 2 3 a\n"), "c.xyz")); },
                ErrorCode::Corrupted, "c.xyz: line 3: \"a\" is not a number (attribute t)");
}

TEST_CASE("xyz writer names its columns and writes values exactly", "[io][xyz][attributes]") {
  TempDir dir("xyz-attributes");
  const std::vector<AttributeField> fields{make_attribute_field("intensity", ScalarType::U16),
                                           make_attribute_field("serial", ScalarType::U64),
                                           make_attribute_field("range", ScalarType::F32),
                                           make_attribute_field("gps_time", ScalarType::F64)};
  PointBlock block = block_with(fields, 3);
  block.normals = {0, 0, 1, 0, 1, 0, 1, 0, 0};
  store_le<std::uint64_t>(block.attributes.column(1).data(), 18446744073709551615ull);
  block.attributes.set(2, 1, 0.1f);
  block.attributes.set(3, 1, 1.0 / 3);
  for (const char* name : {"a.xyz", "a.csv"}) {
    CAPTURE(name);
    const bool csv = std::string(name) == "a.csv";
    const std::string path = dir.file(name);
    PointWriterOptions options;
    options.write_normals = true;
    options.attributes = fields;
    {
      auto writer = open_point_writer(path, options);
      writer->write(block);
      writer->commit();
    }
    const std::string text = text_of(path);
    const std::string head = csv ? "x,y,z,nx,ny,nz,intensity,serial,range,gps_time\n0,1,-0,0,0,1,0,"
                                 : "x y z nx ny nz intensity serial range gps_time\n0 1 -0 0 0 1 0 ";
    CHECK(text.rfind(head + "18446744073709551615", 0) == 0);
    CHECK(text.find("0.1" + std::string(1, csv ? ',' : ' ') + "0.3333333333333333\n") !=
          std::string::npos);
    auto reader = open_point_reader(path);
    CHECK(names_of(reader->attribute_fields()) == names_of(fields));
    const PointBlock back = read_all(*reader);
    CHECK(back.normals == block.normals);
    // Text columns are float64: a float32 reads back as its shortest
    // decimal, which is the float again once converted.
    CHECK(back.attributes.get(2, 1) == 0.1);
    CHECK(static_cast<float>(back.attributes.get(2, 1)) == 0.1f);
    CHECK(back.attributes.get(3, 1) == 1.0 / 3);
    CHECK(back.attributes.get(0, 2) == block.attributes.get(0, 2));
  }
}

TEST_CASE("open_point_writer passes attributes to PLY, PCD and XYZ", "[io][attributes]") {
  TempDir dir("writer-attributes");
  const std::vector<AttributeField> fields{make_attribute_field("intensity", ScalarType::U16),
                                           make_attribute_field("classification", ScalarType::U8)};
  const PointBlock block = block_with(fields, 25);
  for (const char* name : {"w.ply", "w.pcd", "w.csv"}) {
    for (bool ascii : {false, true}) {
      CAPTURE(name, ascii);
      PointWriterOptions options;
      options.ascii = ascii;
      options.attributes = fields;
      const std::string path = dir.file(name);
      {
        auto writer = open_point_writer(path, options);
        writer->write(block);
        writer->commit();
      }
      auto reader = open_point_reader(path);
      CHECK(names_of(reader->attribute_fields()) == names_of(fields));
      const PointBlock back = read_all(*reader);
      REQUIRE(back.attributes.size() == 25);
      for (std::size_t j = 0; j < 2; ++j) {
        for (std::size_t i = 0; i < 25; ++i) CHECK(back.attributes.get(j, i) == block.attributes.get(j, i));
      }
    }
  }
}

}  // namespace sspc::io
