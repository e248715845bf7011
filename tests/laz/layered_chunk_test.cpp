// The layered LAZ chunk codec (LAS point formats 6-10, item versions 3 and
// 4): encode -> decode round trips of generated records (scanner channel
// switches, GPS time sequences, constant fields) and of the shared LAS 1.4
// files chunk by chunk, selective decoding, and corrupt chunks rejected
// with the pinned error code.
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <random>
#include <vector>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/laz/laz_layered_chunk.hpp"
#include "tests/laz/layered_test_support.hpp"

namespace sspc::io::laz {
namespace {

using test::layered_items;

std::size_t record_size(const std::vector<LazItem>& items) {
  std::size_t n = 0;
  for (const LazItem& item : items) n += item.size;
  return n;
}

// Records of point format 6 to 10 with `extra` bytes: four
// scanner channels interleaved in runs, GPS times in several sequences
// with regular and irregular steps, returns in pulses, and fields that stay
// constant (user data) or change rarely.
std::vector<std::uint8_t> make_records(std::uint8_t format, std::uint16_t extra, std::size_t n,
                                       std::uint32_t seed) {
  const std::size_t colour = format == 7 ? 6 : (format == 8 || format == 10) ? 8 : 0;
  const std::size_t wave = format >= 9 ? 29 : 0;
  const std::size_t rs = 30 + colour + wave + extra;
  std::vector<std::uint8_t> out(n * rs);
  std::mt19937 rng(seed);
  std::int32_t x = 100000, y = -50000, z = 300;
  double t[4] = {1000.0, 1000.5, 2e9, -3.25};
  std::uint32_t channel = 0, ret = 1, nret = 1;
  std::uint16_t rgb[4] = {100, 200, 300, 400};
  std::uint64_t wave_offset = 1000;
  std::uint32_t wave_size = 256;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* p = out.data() + i * rs;
    if (rng() % 97 == 0) channel = rng() % 4;
    if (ret >= nret) {
      nret = 1 + rng() % (rng() % 5 == 0 ? 15 : 4);
      ret = 1;
      t[channel] += rng() % 7 == 0 ? 1e-5 * (rng() % 1000) : 1e-5;
    } else {
      ++ret;
    }
    if (rng() % 50 == 0) ret = rng() % 16;  // odd return numbers too
    x += static_cast<std::int32_t>(rng() % 200) - 90;
    y += static_cast<std::int32_t>(rng() % 200) - 110;
    z += static_cast<std::int32_t>(rng() % 21) - 10;
    if (rng() % 1000 == 0) x = static_cast<std::int32_t>(rng());  // a far jump
    store_le<std::int32_t>(p, x);
    store_le<std::int32_t>(p + 4, y);
    store_le<std::int32_t>(p + 8, z);
    store_le<std::uint16_t>(p + 12, static_cast<std::uint16_t>(rng() % 4096));
    p[14] = static_cast<std::uint8_t>(ret | nret << 4);
    p[15] = static_cast<std::uint8_t>((rng() % 200 == 0 ? rng() % 16 : 0) | channel << 4 |
                                      (i / 300 % 2) << 6 | (rng() % 500 == 0) << 7);
    p[16] = static_cast<std::uint8_t>(rng() % 3 == 0 ? 2 : (rng() % 10 == 0 ? rng() % 256 : 1));
    p[17] = 7;  // constant: a zero-byte layer
    store_le<std::int16_t>(p + 18, static_cast<std::int16_t>(static_cast<int>(i % 600) - 300));
    store_le<std::uint16_t>(p + 20, static_cast<std::uint16_t>(1 + i / 1000));
    double gps = t[channel];
    if (i % 777 == 5) gps = -0.0;  // bits, not values, must come back
    std::memcpy(p + 22, &gps, 8);
    std::size_t q = 30;
    if (colour != 0) {
      for (std::size_t c = 0; c < colour / 2; ++c) {
        if (rng() % 3 == 0) rgb[c] = static_cast<std::uint16_t>(rgb[c] + rng() % 600 - 300);
        store_le<std::uint16_t>(p + q + 2 * c, rng() % 10 == 0 ? rgb[0] : rgb[c]);
      }
      q += colour;
    }
    if (wave != 0) {
      // descriptor, offset (same, after the last packet, a step, a jump),
      // size, return point and dx dy dz as floats
      p[q] = static_cast<std::uint8_t>(1 + rng() % 2);
      const std::uint32_t kind = rng() % 4;
      if (kind == 1) wave_offset += wave_size;
      if (kind == 2) wave_offset += rng() % 5000;
      if (kind == 3) wave_offset = (static_cast<std::uint64_t>(rng()) << 32) | rng();
      if (rng() % 5 == 0) wave_size = 100 + rng() % 400;
      store_le<std::uint64_t>(p + q + 1, wave_offset);
      store_le<std::uint32_t>(p + q + 9, wave_size);
      const float f[4] = {static_cast<float>(rng() % 1000) * 0.5f,
                          1e-3f * static_cast<float>(x % 7), -0.25f, static_cast<float>(i % 3)};
      std::memcpy(p + q + 13, f, 16);
      q += wave;
    }
    for (std::uint16_t e = 0; e < extra; ++e) {
      p[q + e] = static_cast<std::uint8_t>(e == 0 ? 42 : (e == 1 ? i & 0xFF : rng() % 4));
    }
  }
  return out;
}

std::vector<std::uint8_t> decode_all(const std::vector<LazItem>& items,
                                     const std::vector<std::uint8_t>& chunk, std::size_t n,
                                     std::size_t rs,
                                     const LayeredSelection& selection = LayeredSelection{}) {
  std::vector<std::uint8_t> out(n * rs);
  ChunkContext where{"test.laz", 0, 0};
  decode_layered_chunk(items, chunk, n, out, where, selection);
  return out;
}

// The byte count of every layer: `layer_count` u32 after the point count.
std::vector<std::uint32_t> layer_sizes(const std::vector<std::uint8_t>& chunk, std::size_t rs,
                                       std::size_t layer_count) {
  std::vector<std::uint32_t> sizes(layer_count);
  for (std::size_t i = 0; i < layer_count; ++i)
    sizes[i] = load_le<std::uint32_t>(chunk.data() + rs + 4 + 4 * i);
  return sizes;
}

ErrorCode code_of(const std::vector<LazItem>& items, const std::vector<std::uint8_t>& chunk,
                  std::size_t n, std::size_t rs) {
  try {
    decode_all(items, chunk, n, rs);
  } catch (const Error& e) {
    INFO(e.what());
    return e.code();
  }
  return ErrorCode::Internal;  // no error: the caller's REQUIRE fails
}

}  // namespace

TEST_CASE("layered chunks round trip generated records", "[laz][layered]") {
  for (std::uint16_t version : {3, 4}) {
    for (std::uint8_t format : {6, 7, 8, 9, 10}) {
      for (std::uint16_t extra : {0, 3}) {
        for (std::size_t n : {1, 2, 5, 20000}) {
          const auto items = layered_items(format, extra, version);
          const std::size_t rs = record_size(items);
          const auto records = make_records(format, extra, n, 11 * n + format);
          const auto chunk = encode_layered_chunk(items, records, n);
          INFO("version " << int(version) << " format " << int(format) << " extra " << extra
                          << " points " << n);
          REQUIRE(decode_all(items, chunk, n, rs) == records);
          if (n > 1) {
            // user data never changes: its layer (the 7th of Point14) is empty
            REQUIRE(layer_sizes(chunk, rs, 9)[6] == 0);
          }
        }
      }
    }
  }
}

TEST_CASE("a layered chunk with constant fields codes them as empty layers", "[laz][layered]") {
  const auto items = layered_items(7, 0);
  std::vector<std::uint8_t> records = make_records(7, 0, 1000, 3);
  for (std::size_t i = 0; i < 1000; ++i) {
    std::uint8_t* p = records.data() + i * 36;
    store_le<std::int32_t>(p + 8, 5);  // z constant
    p[15] = 0;                         // flags and channel
    p[16] = 2;
    std::memcpy(p + 22, records.data() + 22, 8);  // one GPS time
    // one grey: a colour whose channels differ sets the mask's bit 6 in
    // every point, which keeps the layer (as LASzip does)
    for (int c = 0; c < 3; ++c) store_le<std::uint16_t>(p + 30 + 2 * c, 500);
  }
  const auto chunk = encode_layered_chunk(items, records, 1000);
  const auto sizes = layer_sizes(chunk, 36, 10);
  CHECK(sizes[1] > 0);  // z is always kept
  CHECK(sizes[2] == 0);
  CHECK(sizes[3] == 0);
  CHECK(sizes[8] == 0);
  CHECK(sizes[9] == 0);
  REQUIRE(decode_all(items, chunk, 1000, 36) == records);
}

TEST_CASE("selective layered decoding reads positions only", "[laz][layered]") {
  const auto items = layered_items(8, 2);
  const std::size_t n = 5000, rs = 40;
  const auto records = make_records(8, 2, n, 5);
  const auto chunk = encode_layered_chunk(items, records, n);
  const auto xyz = decode_all(items, chunk, n, rs, LayeredSelection::positions());
  for (std::size_t i = 0; i < n; ++i) {
    REQUIRE(std::memcmp(xyz.data() + i * rs, records.data() + i * rs, 12) == 0);
    // skipped fields repeat the first point's
    REQUIRE(std::memcmp(xyz.data() + i * rs + 16, records.data() + 16, 2) == 0);
  }
}

TEST_CASE("the shared LAS 1.4 files round trip chunk by chunk", "[laz][layered][real_data]") {
  for (const char* name : {"autzen_trim_7.las", "test1_4.las"}) {
    auto bytes = test::read_shared_las(name);
    if (!bytes) {
      WARN("skipped: " << name << " is absent from " << SSPC_SHARED_DATA << "/las");
      continue;
    }
    const test::LasFileView las = test::parse_las(std::move(*bytes));
    const std::size_t base = las.point_format == 7 ? 36 : 30;
    const auto items =
        layered_items(las.point_format, static_cast<std::uint16_t>(las.record_length - base));
    REQUIRE(record_size(items) == las.record_length);
    const auto all = las.records();
    const std::size_t rs = las.record_length;
    std::size_t compressed = 0;
    for (std::size_t first = 0; first < las.point_count; first += 50000) {
      const std::size_t n = std::min<std::size_t>(50000, las.point_count - first);
      const auto records = all.subspan(first * rs, n * rs);
      const auto chunk = encode_layered_chunk(items, records, n);
      compressed += chunk.size();
      const auto back = decode_all(items, chunk, n, rs);
      REQUIRE(std::equal(back.begin(), back.end(), records.begin(), records.end()));
    }
    INFO(name << ": " << las.point_count << " points, " << all.size() << " -> " << compressed
              << " bytes");
    CHECK(compressed < all.size() / 3);
  }
}

TEST_CASE("corrupt layered chunks fail with the right error code", "[laz][layered][corrupt]") {
  const auto items = layered_items(7, 1);
  const std::size_t n = 3000, rs = 37;
  const auto records = make_records(7, 1, n, 9);
  const auto chunk = encode_layered_chunk(items, records, n);
  const std::size_t layers = 9 + 1 + 1;

  SECTION("truncated: cut in the layers, in the sizes, in the first point") {
    for (std::size_t keep : {chunk.size() - 1, chunk.size() / 2, rs + 6, rs - 3}) {
      std::vector<std::uint8_t> cut(chunk.begin(), chunk.begin() + static_cast<long>(keep));
      CHECK(code_of(items, cut, n, rs) == ErrorCode::Truncated);
    }
  }
  SECTION("a layer size moved to another layer") {
    std::vector<std::uint8_t> bad = chunk;
    const auto sizes = layer_sizes(chunk, rs, layers);
    REQUIRE(sizes[0] > 8);
    store_le<std::uint32_t>(bad.data() + rs + 4, sizes[0] - 8);      // xy shorter
    store_le<std::uint32_t>(bad.data() + rs + 4 + 4, sizes[1] + 8);  // z longer
    CHECK(code_of(items, bad, n, rs) == ErrorCode::Corrupted);
  }
  SECTION("layer sizes that exceed the chunk") {
    std::vector<std::uint8_t> bad = chunk;
    store_le<std::uint32_t>(bad.data() + rs + 4 + 8, 0xFFFFFFF0u);
    CHECK(code_of(items, bad, n, rs) == ErrorCode::Truncated);
  }
  SECTION("bytes after the layers") {
    std::vector<std::uint8_t> bad = chunk;
    bad.push_back(0);
    CHECK(code_of(items, bad, n, rs) == ErrorCode::Corrupted);
  }
  SECTION("a point count that disagrees with the chunk table") {
    CHECK(code_of(items, chunk, n + 1, rs) == ErrorCode::Corrupted);
  }
  SECTION("far more points than the layers hold stop early") {
    const std::size_t huge = 2000000;
    std::vector<std::uint8_t> bad = chunk;
    store_le<std::uint32_t>(bad.data() + rs, static_cast<std::uint32_t>(huge));
    const auto t0 = std::chrono::steady_clock::now();
    CHECK(code_of(items, bad, huge, rs) == ErrorCode::Corrupted);
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));
  }
  SECTION("flipped layer bytes never crash") {
    std::mt19937 rng(1);
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<std::uint8_t> bad = chunk;
      const std::size_t head = rs + 4 + 4 * layers;
      for (int k = 0; k < 4; ++k)
        bad[head + rng() % (bad.size() - head)] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      try {
        decode_all(items, bad, n, rs);
      } catch (const Error& e) {
        CHECK(e.code() == ErrorCode::Corrupted);
      }
    }
  }
  SECTION("item lists it does not decode") {
    auto v1 = items;
    v1[0].version = 1;
    CHECK(code_of(v1, chunk, n, rs) == ErrorCode::VersionUnsupported);
    auto v2 = items;  // version 2 is read as 3, as LASzip reads it
    for (auto& item : v2) item.version = 2;
    CHECK(decode_all(v2, chunk, n, rs) == records);
    std::vector<LazItem> pointwise = items;
    pointwise[1] = {ItemType::Rgb12, 6, 3};
    CHECK(code_of(pointwise, chunk, n, rs) == ErrorCode::VersionUnsupported);
    std::vector<LazItem> wave_after_bytes = items;
    wave_after_bytes.push_back({ItemType::WavePacket14, 29, 3});
    CHECK(code_of(wave_after_bytes, chunk, n, rs + 29) == ErrorCode::Corrupted);
    std::vector<LazItem> no_point(items.begin() + 1, items.end());
    CHECK(code_of(no_point, chunk, n, 7) == ErrorCode::Corrupted);
  }
}

TEST_CASE("layered chunk codec speed", "[.][laz][layered][bench]") {
  const auto items = layered_items(7, 0);
  const std::size_t n = 50000, rs = 36;
  std::vector<std::uint8_t> records;
  if (auto bytes = test::read_shared_las("autzen_trim_7.las")) {
    const test::LasFileView las = test::parse_las(std::move(*bytes));
    const auto r = las.records().first(n * rs);
    records.assign(r.begin(), r.end());
  } else {
    records = make_records(7, 0, n, 1);
  }
  // Thread CPU time: the machine is shared, wall time would measure the
  // neighbours.
  struct clock {
    using duration = std::chrono::nanoseconds;
    static std::chrono::time_point<clock, duration> now() {
      timespec ts{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return std::chrono::time_point<clock, duration>(
          duration(static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec));
    }
  };
  const int rounds = 10;
  std::vector<std::uint8_t> chunk;
  auto t0 = clock::now();
  for (int i = 0; i < rounds; ++i) chunk = encode_layered_chunk(items, records, n);
  auto t1 = clock::now();
  std::vector<std::uint8_t> out(n * rs);
  for (int i = 0; i < rounds; ++i)
    decode_layered_chunk(items, chunk, n, out, ChunkContext{"bench", 0, 0});
  auto t2 = clock::now();
  LayeredSelection xyz = LayeredSelection::positions();
  for (int i = 0; i < rounds; ++i)
    decode_layered_chunk(items, chunk, n, out, ChunkContext{"bench", 0, 0}, xyz);
  auto t3 = clock::now();
  const auto rate = [&](clock::duration d) {
    return static_cast<double>(n) * rounds / std::chrono::duration<double>(d).count() / 1e6;
  };
  WARN("format 7, " << n << " points, " << chunk.size() << " bytes: encode " << rate(t1 - t0)
                    << " M points/s, decode " << rate(t2 - t1) << " M points/s, xyz only "
                    << rate(t3 - t2) << " M points/s (one thread, CPU time)");

  // A real file's chunks as they are (COPC, point format 6).
  if (auto bytes = test::read_shared_las("lone-star.copc.laz")) {
    const test::LasFileView laz = test::parse_las(std::move(*bytes));
    const auto chunks = test::read_chunk_table(laz, kVariableChunkSize);
    std::vector<std::uint8_t> all(laz.point_count * laz.record_length);
    const auto u0 = clock::now();
    for (int round = 0; round < 3; ++round) {
      std::size_t done = 0;
      for (std::size_t c = 0; c < chunks.size(); ++c) {
        const auto& e = chunks[c];
        decode_layered_chunk(
            laz.items, std::span<const std::uint8_t>(laz.bytes).subspan(e.offset, e.bytes),
            e.points, std::span<std::uint8_t>(all).subspan(done * 30, e.points * 30),
            ChunkContext{"bench", c, e.offset});
        done += e.points;
      }
    }
    const auto u1 = clock::now();
    WARN("lone-star.copc.laz, " << laz.point_count << " points in " << chunks.size()
                                << " chunks: decode "
                                << static_cast<double>(laz.point_count) * 3 /
                                       std::chrono::duration<double>(u1 - u0).count() / 1e6
                                << " M points/s (one thread, CPU time)");
  }
}

}  // namespace sspc::io::laz
