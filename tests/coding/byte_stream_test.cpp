#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "engine/coding/byte_stream.hpp"
#include "error/error.hpp"
#include "tests/error_test_support.hpp"
#include "test_random.hpp"

using sspc::Error;
using sspc::ErrorCode;
using sspc::test::code_of;
using sspc::engine::ByteReader;
using sspc::engine::ByteWriter;

namespace {

using Bytes = std::vector<std::uint8_t>;

std::string message_of(auto&& action) {
  try {
    action();
  } catch (const Error& e) {
    return e.what();
  }
  FAIL("no sspc::Error thrown");
  return {};
}

Bytes varint_bytes(std::uint64_t value) {
  ByteWriter w;
  w.write_varint(value);
  return w.take();
}

}  // namespace

TEST_CASE("fixed-width integers are little-endian", "[byte_stream]") {
  ByteWriter w;
  w.write_u8(0xAB);
  w.write_u16(0x0102);
  w.write_u32(0x03040506u);
  w.write_u64(0x0708090A0B0C0D0Eull);
  const Bytes expected = {0xAB, 0x02, 0x01, 0x06, 0x05, 0x04, 0x03, 0x0E,
                          0x0D, 0x0C, 0x0B, 0x0A, 0x09, 0x08, 0x07};
  CHECK(w.bytes() == expected);

  ByteReader r(w.bytes(), "fixed");
  CHECK(r.read_u8() == 0xAB);
  CHECK(r.read_u16() == 0x0102);
  CHECK(r.read_u32() == 0x03040506u);
  CHECK(r.read_u64() == 0x0708090A0B0C0D0Eull);
  CHECK(r.remaining() == 0);
  r.expect_end();
}

TEST_CASE("floats keep their exact bit patterns", "[byte_stream]") {
  const float floats[] = {0.0f, -0.0f, 1.5f, -3.25e-38f,
                          std::numeric_limits<float>::infinity(),
                          std::numeric_limits<float>::denorm_min(),
                          std::bit_cast<float>(0x7FC01234u)};
  const double doubles[] = {0.0, -0.0, 0.1, -1e308,
                            -std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::denorm_min(),
                            std::bit_cast<double>(0x7FF8000000ABCDEFull)};
  ByteWriter w;
  for (float f : floats) w.write_f32(f);
  for (double d : doubles) w.write_f64(d);
  CHECK(w.size() == 7 * 4 + 7 * 8);

  ByteReader r(w.bytes(), "floats");
  for (float f : floats) {
    CHECK(std::bit_cast<std::uint32_t>(r.read_f32()) == std::bit_cast<std::uint32_t>(f));
  }
  for (double d : doubles) {
    CHECK(std::bit_cast<std::uint64_t>(r.read_f64()) == std::bit_cast<std::uint64_t>(d));
  }
  r.expect_end();

  ByteWriter one;
  one.write_f32(1.0f);
  CHECK(one.bytes() == Bytes{0x00, 0x00, 0x80, 0x3F});
}

TEST_CASE("varints use the LEB128 layout at every length", "[byte_stream]") {
  CHECK(varint_bytes(0) == Bytes{0x00});
  CHECK(varint_bytes(127) == Bytes{0x7F});
  CHECK(varint_bytes(128) == Bytes{0x80, 0x01});
  CHECK(varint_bytes(300) == Bytes{0xAC, 0x02});
  CHECK(varint_bytes(std::numeric_limits<std::uint64_t>::max()) ==
        Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01});

  for (int bits = 0; bits <= 64; ++bits) {
    const std::uint64_t edge = bits == 64 ? ~0ull : (1ull << bits);
    for (std::uint64_t value : {edge - 1, edge, edge + 1}) {
      const Bytes bytes = varint_bytes(value);
      const std::size_t expected_size =
          value == 0 ? 1 : (static_cast<std::size_t>(std::bit_width(value)) + 6) / 7;
      CHECK(bytes.size() == expected_size);
      ByteReader r(bytes, "varint");
      CHECK(r.read_varint() == value);
      r.expect_end();
    }
  }
}

TEST_CASE("signed varints zigzag small magnitudes to short codes", "[byte_stream]") {
  ByteWriter w;
  w.write_signed_varint(0);
  w.write_signed_varint(-1);
  w.write_signed_varint(1);
  w.write_signed_varint(-2);
  w.write_signed_varint(-64);
  w.write_signed_varint(64);
  CHECK(w.bytes() == Bytes{0x00, 0x01, 0x02, 0x03, 0x7F, 0x80, 0x01});

  const std::int64_t extremes[] = {std::numeric_limits<std::int64_t>::min(),
                                   std::numeric_limits<std::int64_t>::max(),
                                   std::numeric_limits<std::int64_t>::min() + 1,
                                   -4294967296ll, 4294967295ll};
  ByteWriter x;
  for (auto v : extremes) x.write_signed_varint(v);
  ByteReader r(x.bytes(), "zigzag");
  for (auto v : extremes) CHECK(r.read_signed_varint() == v);
  r.expect_end();
}

TEST_CASE("a long random mix of fields round-trips", "[byte_stream]") {
  sspc::test::SplitMix64 rng(11);
  ByteWriter w;
  std::vector<std::pair<int, std::uint64_t>> fields;
  for (int i = 0; i < 20000; ++i) {
    const int kind = static_cast<int>(rng.below(7));
    std::uint64_t v = rng.next() >> rng.below(64);
    fields.emplace_back(kind, v);
    switch (kind) {
      case 0: w.write_u8(static_cast<std::uint8_t>(v)); break;
      case 1: w.write_u16(static_cast<std::uint16_t>(v)); break;
      case 2: w.write_u32(static_cast<std::uint32_t>(v)); break;
      case 3: w.write_u64(v); break;
      case 4: w.write_varint(v); break;
      case 5: w.write_signed_varint(static_cast<std::int64_t>(v)); break;
      case 6: w.write_f64(std::bit_cast<double>(v)); break;
    }
  }
  ByteReader r(w.bytes(), "mix");
  for (const auto& [kind, v] : fields) {
    switch (kind) {
      case 0: REQUIRE(r.read_u8() == static_cast<std::uint8_t>(v)); break;
      case 1: REQUIRE(r.read_u16() == static_cast<std::uint16_t>(v)); break;
      case 2: REQUIRE(r.read_u32() == static_cast<std::uint32_t>(v)); break;
      case 3: REQUIRE(r.read_u64() == v); break;
      case 4: REQUIRE(r.read_varint() == v); break;
      case 5: REQUIRE(r.read_signed_varint() == static_cast<std::int64_t>(v)); break;
      case 6: REQUIRE(std::bit_cast<std::uint64_t>(r.read_f64()) == v); break;
    }
  }
  r.expect_end();
}

TEST_CASE("raw bytes are views and take() empties the writer", "[byte_stream]") {
  const Bytes payload = {1, 2, 3, 4, 5};
  ByteWriter w;
  w.write_u8(9);
  w.write_bytes(payload);
  w.write_bytes({});
  const Bytes taken = w.take();
  CHECK(w.size() == 0);
  CHECK(taken == Bytes{9, 1, 2, 3, 4, 5});

  ByteReader r(taken, "raw");
  CHECK(r.read_u8() == 9);
  const auto view = r.read_bytes(5);
  CHECK(view.data() == taken.data() + 1);
  CHECK(Bytes(view.begin(), view.end()) == payload);
  CHECK(r.read_bytes(0).empty());
  r.expect_end();
}

TEST_CASE("short reads are Truncated with the position in the message",
          "[byte_stream]") {
  const Bytes three = {1, 2, 3};
  ByteReader r(three, "tile 3 frames stream");
  CHECK(r.read_u8() == 1);
  CHECK(message_of([&] { r.read_u32(); }) ==
        "tile 3 frames stream: needs 4 bytes at offset 1, 2 left");
  CHECK(r.offset() == 1);  // a failed read does not move
  CHECK(code_of([&] { r.read_u32(); }) == ErrorCode::Truncated);
  CHECK(code_of([&] { r.read_u64(); }) == ErrorCode::Truncated);
  CHECK(code_of([&] { r.read_f32(); }) == ErrorCode::Truncated);
  CHECK(code_of([&] { r.read_f64(); }) == ErrorCode::Truncated);
  CHECK(code_of([&] { r.read_bytes(3); }) == ErrorCode::Truncated);
  CHECK(r.read_u16() == 0x0302);
  CHECK(code_of([&] { r.read_u8(); }) == ErrorCode::Truncated);
  CHECK(code_of([&] { r.read_u16(); }) == ErrorCode::Truncated);
  CHECK(code_of([&] { r.read_varint(); }) == ErrorCode::Truncated);
  CHECK(code_of([&] { r.read_signed_varint(); }) == ErrorCode::Truncated);

  const Bytes cut_varint = {0x80, 0x80};
  ByteReader v(cut_varint, "cut");
  CHECK(message_of([&] { v.read_varint(); }) ==
        "cut: needs 1 bytes at offset 2, 0 left (varint started at offset 0)");
  CHECK(v.offset() == 0);

  ByteReader empty({}, "empty");
  CHECK(empty.remaining() == 0);
  CHECK(code_of([&] { empty.read_u8(); }) == ErrorCode::Truncated);
  empty.expect_end();
}

TEST_CASE("malformed varints are Corrupted", "[byte_stream]") {
  // Eleven bytes: the continuation bit is still set on the tenth.
  const Bytes too_long = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
                          0xFF, 0xFF, 0xFF, 0x81, 0x00};
  ByteReader a(too_long, "long");
  CHECK(code_of([&] { a.read_varint(); }) == ErrorCode::Corrupted);
  CHECK(a.offset() == 0);

  // Ten bytes whose last one carries bits above bit 63.
  const Bytes overflow = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
                          0xFF, 0xFF, 0xFF, 0xFF, 0x02};
  ByteReader b(overflow, "overflow");
  CHECK(message_of([&] { b.read_varint(); }) ==
        "overflow: varint at offset 0 overflows 64 bits");

  // A padded encoding of 1 would make the format ambiguous.
  const Bytes padded = {0x81, 0x00};
  ByteReader c(padded, "padded");
  CHECK(code_of([&] { c.read_varint(); }) == ErrorCode::Corrupted);
  ByteReader d(padded, "padded");
  CHECK(code_of([&] { d.read_signed_varint(); }) == ErrorCode::Corrupted);
}

TEST_CASE("leftover bytes and oversized counts are rejected", "[byte_stream]") {
  const Bytes bytes = {0x05, 0xAC, 0x02, 0x07};
  ByteReader r(bytes, "counts");
  CHECK(r.read_count(5, "point count") == 5);
  CHECK(message_of([&] { r.read_count(299, "patch count"); }) ==
        "counts: patch count at offset 1 is 300, over the limit of 299");
  CHECK(code_of([&] { r.read_count(299, "patch count"); }) == ErrorCode::LimitExceeded);
  CHECK(r.offset() == 1);
  CHECK(r.read_count(300, "patch count") == 300);
  CHECK(message_of([&] { r.expect_end(); }) ==
        "counts: 1 unexpected bytes left at offset 3");
  CHECK(code_of([&] { r.expect_end(); }) == ErrorCode::Corrupted);
}
