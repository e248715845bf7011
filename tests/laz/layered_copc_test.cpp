// Real layered LAZ: every chunk of the shared COPC files decoded and
// compared, as a set of points, with the uncompressed LAS file holding the
// same points (reordered, with another offset, in an older point format);
// and the decoded records coded again give the file's chunk bytes.
// Skipped when the shared data is absent.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <vector>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/laz/laz_layered_chunk.hpp"
#include "tests/laz/layered_test_support.hpp"

namespace sspc::io::laz {
namespace {

// What both point formats hold, in the LAS file's coordinate grid.
struct PointKey {
  std::int64_t x, y, z;
  std::uint16_t intensity;
  std::uint8_t return_number, returns, classification, user_data;
  std::uint16_t point_source;
  std::uint64_t gps_time;
  std::uint16_t r, g, b;
  auto tie() const {
    return std::tie(x, y, z, intensity, return_number, returns, classification, user_data,
                    point_source, gps_time, r, g, b);
  }
  bool operator<(const PointKey& o) const { return tie() < o.tie(); }
  bool operator==(const PointKey& o) const { return tie() == o.tie(); }
};

// A point format 6/7 record, moved by `shift` grid steps.
PointKey key_of_14(const std::uint8_t* p, bool rgb, const std::int64_t shift[3]) {
  PointKey k{};
  k.x = load_le<std::int32_t>(p) + shift[0];
  k.y = load_le<std::int32_t>(p + 4) + shift[1];
  k.z = load_le<std::int32_t>(p + 8) + shift[2];
  k.intensity = load_le<std::uint16_t>(p + 12);
  k.return_number = p[14] & 0x0F;
  k.returns = p[14] >> 4;
  k.classification = p[16];
  k.user_data = p[17];
  k.point_source = load_le<std::uint16_t>(p + 20);
  k.gps_time = load_le<std::uint64_t>(p + 22);
  if (rgb) {
    k.r = load_le<std::uint16_t>(p + 30);
    k.g = load_le<std::uint16_t>(p + 32);
    k.b = load_le<std::uint16_t>(p + 34);
  }
  return k;
}

// A point format 1/3 record.
PointKey key_of_10(const std::uint8_t* p, bool rgb) {
  PointKey k{};
  k.x = load_le<std::int32_t>(p);
  k.y = load_le<std::int32_t>(p + 4);
  k.z = load_le<std::int32_t>(p + 8);
  k.intensity = load_le<std::uint16_t>(p + 12);
  k.return_number = p[14] & 0x07;
  k.returns = (p[14] >> 3) & 0x07;
  k.classification = p[15] & 0x1F;
  k.user_data = p[17];
  k.point_source = load_le<std::uint16_t>(p + 18);
  k.gps_time = load_le<std::uint64_t>(p + 20);
  if (rgb) {
    k.r = load_le<std::uint16_t>(p + 28);
    k.g = load_le<std::uint16_t>(p + 30);
    k.b = load_le<std::uint16_t>(p + 32);
  }
  return k;
}

}  // namespace

TEST_CASE("the shared COPC files decode to the points of their LAS pairs",
          "[laz][layered][real_data]") {
  const struct {
    const char* laz;
    const char* las;
  } pairs[] = {{"1.2-with-color.copc.laz", "1.2-with-color.las"},
               {"lone-star.copc.laz", "lone-star.las"}};
  for (const auto& pair : pairs) {
    auto laz_bytes = test::read_shared_las(pair.laz);
    auto las_bytes = test::read_shared_las(pair.las);
    if (!laz_bytes || !las_bytes) {
      WARN("skipped: " << pair.laz << " or " << pair.las << " is absent from " << SSPC_SHARED_DATA
                       << "/las");
      continue;
    }
    const test::LasFileView laz = test::parse_las(std::move(*laz_bytes));
    const test::LasFileView las = test::parse_las(std::move(*las_bytes));
    REQUIRE(laz.compressed);
    REQUIRE(laz.point_count == las.point_count);
    const bool rgb = laz.point_format == 7;
    const std::size_t rs = laz.record_length;

    const auto chunks = test::read_chunk_table(laz, kVariableChunkSize);
    std::vector<std::uint8_t> records(laz.point_count * rs);
    std::size_t done = 0, reencoded_equal = 0;
    for (std::size_t c = 0; c < chunks.size(); ++c) {
      const test::ChunkEntry& e = chunks[c];
      REQUIRE(e.offset + e.bytes <= laz.bytes.size());
      REQUIRE(done + e.points <= laz.point_count);
      const auto chunk = std::span<const std::uint8_t>(laz.bytes).subspan(e.offset, e.bytes);
      const auto out = std::span<std::uint8_t>(records).subspan(done * rs, e.points * rs);
      decode_layered_chunk(laz.items, chunk, e.points, out, ChunkContext{pair.laz, c, e.offset});
      const auto again = encode_layered_chunk(laz.items, out, e.points);
      if (std::equal(again.begin(), again.end(), chunk.begin(), chunk.end())) ++reencoded_equal;
      done += e.points;
    }
    REQUIRE(done == laz.point_count);
    INFO(pair.laz << ": " << chunks.size() << " chunks, " << reencoded_equal
                  << " coded again byte for byte");
    CHECK(reencoded_equal == chunks.size());

    // The same grid, the offsets a whole number of steps apart.
    std::int64_t shift[3];
    for (int i = 0; i < 3; ++i) {
      REQUIRE(laz.scale[i] == las.scale[i]);
      const double steps = (laz.offset[i] - las.offset[i]) / las.scale[i];
      shift[i] = std::llround(steps);
      REQUIRE(std::abs(steps - static_cast<double>(shift[i])) < 1e-3);
    }
    std::vector<PointKey> a, b;
    a.reserve(laz.point_count);
    b.reserve(las.point_count);
    for (std::size_t i = 0; i < laz.point_count; ++i)
      a.push_back(key_of_14(records.data() + i * rs, rgb, shift));
    const auto las_records = las.records();
    for (std::size_t i = 0; i < las.point_count; ++i) {
      b.push_back(key_of_10(las_records.data() + i * las.record_length, rgb));
    }
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < a.size(); ++i) differing += a[i] == b[i] ? 0 : 1;
    INFO(pair.laz << ": " << differing << " of " << a.size() << " sorted points differ");
    CHECK(differing == 0);
  }
}

TEST_CASE("a real COPC chunk cut short or with moved layer sizes is rejected",
          "[laz][layered][real_data][corrupt]") {
  auto bytes = test::read_shared_las("lone-star.copc.laz");
  if (!bytes) {
    WARN("skipped: lone-star.copc.laz is absent from " << SSPC_SHARED_DATA << "/las");
    return;
  }
  const test::LasFileView laz = test::parse_las(std::move(*bytes));
  const auto chunks = test::read_chunk_table(laz, kVariableChunkSize);
  REQUIRE(!chunks.empty());
  const test::ChunkEntry& e = chunks.back();
  const std::vector<std::uint8_t> chunk(laz.bytes.begin() + static_cast<long>(e.offset),
                                        laz.bytes.begin() + static_cast<long>(e.offset + e.bytes));
  std::vector<std::uint8_t> out(e.points * 30);
  const ChunkContext where{"lone-star.copc.laz", chunks.size() - 1, e.offset};
  const auto code = [&](const std::vector<std::uint8_t>& c) {
    try {
      decode_layered_chunk(laz.items, c, e.points, out, where);
    } catch (const Error& err) {
      INFO(err.what());
      CHECK(std::string(err.what()).find("lone-star.copc.laz: chunk") != std::string::npos);
      return err.code();
    }
    return ErrorCode::Internal;
  };
  std::vector<std::uint8_t> cut(chunk.begin(), chunk.end() - 10);
  CHECK(code(cut) == ErrorCode::Truncated);
  std::vector<std::uint8_t> moved = chunk;
  const auto xy = load_le<std::uint32_t>(moved.data() + 34);
  const auto z = load_le<std::uint32_t>(moved.data() + 38);
  store_le<std::uint32_t>(moved.data() + 34, xy - 100);
  store_le<std::uint32_t>(moved.data() + 38, z + 100);
  CHECK(code(moved) == ErrorCode::Corrupted);
}

}  // namespace sspc::io::laz
