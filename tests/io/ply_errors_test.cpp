// Every malformed PLY input the reader must reject, each with its code and
// a message that names the file and the place.
#include "io/byte_order.hpp"
#include "io/ply_reader.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

using test::require_error;
using test::to_bytes;

void require_open_error(const std::string& text, ErrorCode code,
                        std::string_view fragment) {
  require_error([&] { open_ply_reader_from_bytes(to_bytes(text), "bad.ply"); }, code,
                fragment);
  // Every message starts with the file name.
  require_error([&] { open_ply_reader_from_bytes(to_bytes(text), "bad.ply"); }, code,
                "bad.ply: ");
}

void require_read_error(const std::vector<std::uint8_t>& bytes, ErrorCode code,
                        std::string_view fragment) {
  auto reader = open_ply_reader_from_bytes(bytes, "bad.ply");
  require_error([&] { read_all(*reader); }, code, fragment);
  // A failed reader keeps failing the same way instead of reading garbage.
  PointBlock block;
  require_error([&] { reader->read(block, 10); }, code, fragment);
}

const std::string kXyz = "property float x\nproperty float y\nproperty float z\n";

std::vector<std::uint8_t> float_body(const std::string& header, std::size_t values) {
  std::vector<std::uint8_t> bytes = to_bytes(header);
  for (std::size_t i = 0; i < values; ++i) {
    std::uint8_t b[4];
    store_le(b, static_cast<float>(i));
    bytes.insert(bytes.end(), b, b + 4);
  }
  return bytes;
}

}  // namespace

TEST_CASE("a missing ply file is an Io error naming it", "[io][ply][errors]") {
  require_error([] { open_ply_reader("/nonexistent/dir/cloud.ply"); }, ErrorCode::Io,
                "/nonexistent/dir/cloud.ply");
}

TEST_CASE("ply header errors are Corrupted with the line", "[io][ply][errors]") {
  require_open_error("", ErrorCode::Corrupted, "not a PLY file");
  require_open_error("hello world\n", ErrorCode::Corrupted, "line 1: not a PLY file");
  require_open_error(std::string(100, 'p'), ErrorCode::Corrupted, "not a PLY file");
  require_open_error("plyx\nformat ascii 1.0\n", ErrorCode::Corrupted, "not a PLY file");
  require_open_error("ply\nformat binary_middle_endian 1.0\nelement vertex 0\n" + kXyz +
                         "end_header\n",
                     ErrorCode::Corrupted, "line 2: unknown format");
  require_open_error("ply\nformat ascii 1.0\nelement vertex 0\nproperty float32 x\n"
                     "property vec3 y\nproperty float z\nend_header\n",
                     ErrorCode::Corrupted, "line 5: unknown property type \"vec3\"");
  require_open_error("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
                     "property float y\nend_header\n",
                     ErrorCode::Corrupted, "no property z");
  require_open_error("ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int v\n"
                     "end_header\n",
                     ErrorCode::Corrupted, "no vertex element");
  require_open_error("ply\nformat ascii 1.0\nelement vertex 1\n" + kXyz,
                     ErrorCode::Corrupted, "header not terminated");
  require_open_error("ply\nformat ascii 1.0\nproperty float x\n", ErrorCode::Corrupted,
                     "line 3: property before any element");
  require_open_error("ply\nformat ascii 1.0\nelement vertex -1\n" + kXyz + "end_header\n",
                     ErrorCode::Corrupted, "line 3: element count");
  require_open_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int x\n"
                     "property float y\nproperty float z\nend_header\n",
                     ErrorCode::Corrupted, "not an integer type");
  require_open_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar int x\n"
                     "property float y\nproperty float z\nend_header\n",
                     ErrorCode::Corrupted, "vertex property x is a list");
  require_open_error("ply\nformat ascii 1.0\nelement vertex 1\n" + kXyz +
                         "property float x\nend_header\n",
                     ErrorCode::Corrupted, "appears twice");
  require_open_error("ply\nelement vertex 1\n" + kXyz + "end_header\n",
                     ErrorCode::Corrupted, "no format line");
  require_open_error("ply\nformat ascii 1.0\nmaterial 1\n", ErrorCode::Corrupted,
                     "line 3: unknown header keyword");
}

TEST_CASE("a ply version other than 1.0 is VersionUnsupported", "[io][ply][errors]") {
  require_open_error("ply\nformat ascii 2.0\nelement vertex 0\n" + kXyz + "end_header\n",
                     ErrorCode::VersionUnsupported, "line 2: unsupported PLY version");
}

TEST_CASE("binary ply with fewer vertices than declared is Truncated", "[io][ply][errors]") {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 5\n" + kXyz + "end_header\n";
  // 3 whole vertices and a part of the fourth.
  require_error([&] { open_ply_reader_from_bytes(float_body(header, 10), "bad.ply"); },
                ErrorCode::Truncated, "declares 5 records of at least 12 bytes, but the file "
                                      "holds at most 3 of them");
}

TEST_CASE("absurd binary vertex counts are Truncated before any allocation",
          "[io][ply][errors]") {
  for (const char* count : {"1000000000000", "18446744073709551615", "1537228672809129302"}) {
    CAPTURE(count);
    const std::string header = std::string("ply\nformat binary_big_endian 1.0\nelement vertex ") +
                               count + "\n" + kXyz + "end_header\n";
    require_error([&] { open_ply_reader_from_bytes(float_body(header, 3), "bad.ply"); },
                  ErrorCode::Truncated, "byte offset");
  }
  // The budget covers the elements before the vertices too.
  const std::string faces_first =
      "ply\nformat binary_little_endian 1.0\nelement face 4000000000\n"
      "property list uchar int v\nelement vertex 1\n" + kXyz + "end_header\n";
  require_error([&] { open_ply_reader_from_bytes(float_body(faces_first, 3), "bad.ply"); },
                ErrorCode::Truncated, "element face declares 4000000000");
  // So do ascii files: a record takes at least two bytes per property.
  require_open_error("ply\nformat ascii 1.0\nelement vertex 99999999999\n" + kXyz +
                         "end_header\n1 2 3\n",
                     ErrorCode::Truncated, "element vertex declares 99999999999");
}

TEST_CASE("binary ply truncated inside list records is Truncated", "[io][ply][errors]") {
  SECTION("in the faces before the vertices") {
    std::vector<std::uint8_t> bytes = to_bytes(
        "ply\nformat binary_little_endian 1.0\nelement face 2\nproperty list uchar int v\n"
        "element vertex 1\n" + kXyz + "end_header\n");
    // Face 0 says 200 indices, then the file ends well before them.
    bytes.push_back(200);
    bytes.resize(bytes.size() + 20, 0);
    require_error([&] { open_ply_reader_from_bytes(bytes, "bad.ply"); }, ErrorCode::Truncated,
                  "file ends after 0 of 2 records of element face");
  }
  SECTION("in vertices that carry a list") {
    std::vector<std::uint8_t> bytes = to_bytes(
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
        "property list uchar uchar l\n" + kXyz + "end_header\n");
    for (int v = 0; v < 2; ++v) {
      bytes.push_back(0);
      bytes.resize(bytes.size() + 12, 0);
    }
    bytes.push_back(250);
    bytes.resize(bytes.size() + 30, 0);
    require_read_error(bytes, ErrorCode::Truncated, "file ends after 2 of 3 vertices");
  }
  SECTION("a negative list length is Corrupted") {
    std::vector<std::uint8_t> bytes = to_bytes(
        "ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
        "property list char uchar l\n" + kXyz + "end_header\n");
    bytes.push_back(0xFF);
    bytes.resize(bytes.size() + 12, 0);
    require_read_error(bytes, ErrorCode::Corrupted, "negative list length");
  }
}

TEST_CASE("ascii ply data errors name the line", "[io][ply][errors]") {
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\n" + kXyz + "end_header\n";
  SECTION("fewer vertex lines than declared") {
    require_read_error(to_bytes(header + "1.000 2.000 3.000\n4.000 5.000 6.000\n"),
                       ErrorCode::Truncated, "line 10: file ends after 2 of 3 vertices");
  }
  SECTION("a short line") {
    require_read_error(to_bytes(header + "1.0 2.0 3.0\n4.0 5.0\n7.0 8.0 9.0\n"), ErrorCode::Truncated,
                       "line 9: vertex 1 of 3 is short: 2 values read, property z missing");
  }
  SECTION("a token that is not a number") {
    require_read_error(to_bytes(header + "1 2 3\n4 5 6\n7 eight 9\n"), ErrorCode::Corrupted,
                       "line 10: \"eight\" is not a number (vertex 2, property y)");
    require_read_error(to_bytes(header + "1 2 3\n4 5 6,\n7 8 9\n"), ErrorCode::Corrupted,
                       "line 9: \"6,\" is not a number");
  }
  SECTION("more values than properties") {
    require_read_error(to_bytes(header + "1 2 3 4\n4 5 6\n7 8 9\n"), ErrorCode::Corrupted,
                       "line 8: vertex 0 has more values than its properties");
  }
  SECTION("a list longer than its line") {
    const std::string h = "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar int l\n" +
                          kXyz + "end_header\n";
    require_read_error(to_bytes(h + "5 1 2 3\n"), ErrorCode::Truncated,
                       "line 9: vertex 0 is short: list of 5 has 3 values");
    require_read_error(to_bytes(h + "-1 1 2 3 4 5 6\n"), ErrorCode::Corrupted,
                       "\"-1\" is not a list length");
  }
  SECTION("faces before the vertices end early") {
    const std::string h = "ply\nformat ascii 1.0\nelement face 3\nproperty list uchar int v\n"
                          "element vertex 1\n" + kXyz + "end_header\n";
    require_open_error(h + "3 0 1 2\n3 0 1 2\n", ErrorCode::Truncated,
                       "file ends after 2 of 3 records of element face");
  }
}

TEST_CASE("a block of zero points is an invalid argument", "[io][ply][errors]") {
  auto reader = open_ply_reader_from_bytes(
      to_bytes("ply\nformat ascii 1.0\nelement vertex 1\n" + kXyz + "end_header\n1 2 3\n"));
  PointBlock block;
  require_error([&] { reader->read(block, 0); }, ErrorCode::InvalidArgument);
}

}  // namespace sspc::io
