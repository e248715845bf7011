// Corrupt LAZ input gives the pinned error codes, with messages that name
// the file and the chunk: truncated and flipped chunks, wrong chunk
// tables, unknown items and versions.
#include <catch2/catch.hpp>
#include <tbb/global_control.h>

#include <cstring>
#include <string>

#include "error/error.hpp"
#include "io/byte_source.hpp"
#include "io/laz/laz_chunk_table.hpp"
#include "io/laz/laz_pointwise_chunk.hpp"
#include "io/laz/laz_record_reader.hpp"
#include "io/laz/laz_record_writer.hpp"
#include "io/laz/laz_vlr.hpp"
#include "laz_test_support.hpp"
#include "laz_written_cloud.hpp"

namespace sspc::io::laz {
namespace {

using test::error_of;
using test::read_all;
using test::reader_of;
using test::Written;
using test::write_cloud;

}  // namespace

TEST_CASE("laz writer output decodes back, chunk by chunk too", "[laz][errors]") {
  const auto w = write_cloud(2500, 1000);
  auto reader = reader_of(w.file, 2500, w.result.vlr);
  REQUIRE(reader.chunks().size() == 3);
  CHECK(reader.chunks().point_counts[2] == 500);
  CHECK(read_all(reader) == w.records);
  reader.seek_chunk(1);
  std::vector<std::uint8_t> part(1500 * Written::kLength);
  CHECK(reader.read(part, 1500) == 1500);
  CHECK(std::equal(part.begin(), part.end(), w.records.begin() + 1000 * Written::kLength));
}

TEST_CASE("laz writer gives the same bytes with 1 and 2 threads", "[laz][errors]") {
  std::vector<std::uint8_t> one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = write_cloud(9000, 1000).file;
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = write_cloud(9000, 1000).file;
  }
  CHECK(one == two);
}

TEST_CASE("laz truncated chunks are Truncated or Corrupted, naming file and chunk", "[laz][errors]") {
  const auto w = write_cloud(2500, 1000);
  auto reader = reader_of(w.file, 2500, w.result.vlr);
  const auto& t = reader.chunks();
  const std::span<const std::uint8_t> chunk1(w.file.data() + t.offsets[1], t.sizes[1]);
  std::vector<std::uint8_t> records(1000 * Written::kLength);
  const ChunkContext where{"bad.laz", 1, t.offsets[1]};
  // Cut inside the coded points.
  auto e = error_of([&] { decode_pointwise_chunk(w.result.vlr.items, chunk1.first(chunk1.size() / 2), 1000, records, where); });
  CHECK(e.code() == ErrorCode::Corrupted);
  CHECK_THAT(e.what(), Catch::Contains("bad.laz") && Catch::Contains("chunk 1") &&
                           Catch::Contains(std::to_string(t.offsets[1])));
  // Cut inside the raw first record.
  e = error_of([&] { decode_pointwise_chunk(w.result.vlr.items, chunk1.first(10), 1000, records, where); });
  CHECK(e.code() == ErrorCode::Truncated);
  // The file itself cut inside the last chunk: the table is gone with it.
  std::vector<std::uint8_t> cut(w.file.begin(), w.file.begin() + static_cast<std::ptrdiff_t>(t.offsets[2] + 10));
  e = error_of([&] { reader_of(cut, 2500, w.result.vlr); });
  CHECK((e.code() == ErrorCode::Corrupted || e.code() == ErrorCode::Truncated));
}

TEST_CASE("laz flipped bytes in a chunk are Corrupted", "[laz][errors]") {
  const auto w = write_cloud(2500, 1000);
  const auto table = reader_of(w.file, 2500, w.result.vlr).chunks();
  int detected = 0;
  for (std::size_t at : {100u, 900u, 2000u, 3000u}) {
    auto bad = w.file;
    const std::size_t pos = table.offsets[0] + Written::kLength + at;
    REQUIRE(pos < table.offsets[1]);
    bad[pos] ^= 0x5A;
    bad[pos + 1] ^= 0xA5;
    auto reader = reader_of(bad, 2500, w.result.vlr);
    try {
      const auto back = read_all(reader);
      CHECK(back != w.records);  // never silently the same
    } catch (const Error& e) {
      CHECK(e.code() == ErrorCode::Corrupted);
      CHECK_THAT(e.what(), Catch::Contains("chunk 0"));
      ++detected;
    }
  }
  // The decoder stops at another byte than the chunk's end: caught.
  CHECK(detected >= 3);
}

TEST_CASE("laz reader reports a bad chunk again on the next read, never skips it", "[laz][errors]") {
  // Nine chunks: the bad one decodes in a batch ahead of the one read.
  const auto w = write_cloud(9000, 1000);
  const auto table = reader_of(w.file, 9000, w.result.vlr).chunks();
  auto bad = w.file;
  for (std::size_t k = 0; k < 8; ++k) bad[table.offsets[6] + Written::kLength + 200 + k] ^= 0xFF;
  auto reader = reader_of(bad, 9000, w.result.vlr);
  std::vector<std::uint8_t> out(9000 * Written::kLength);
  std::size_t done = 0;
  const auto read_more = [&] {
    while (std::size_t n = reader.read(std::span<std::uint8_t>(out).subspan(done * Written::kLength), 700)) done += n;
  };
  auto e = error_of(read_more);
  CHECK(e.code() == ErrorCode::Corrupted);
  CHECK_THAT(e.what(), Catch::Contains("chunk 6"));
  CHECK(done <= 6000);
  CHECK(std::equal(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(done * Written::kLength), w.records.begin()));
  e = error_of(read_more);
  CHECK_THAT(e.what(), Catch::Contains("chunk 6"));
  // Past it by seeking, the rest reads.
  reader.seek_chunk(7);
  std::vector<std::uint8_t> tail(2000 * Written::kLength);
  CHECK(reader.read(tail, 2000) == 2000);
  CHECK(std::equal(tail.begin(), tail.end(), w.records.begin() + 7000 * Written::kLength));
}

TEST_CASE("laz wrong chunk tables are Corrupted", "[laz][errors]") {
  // A table that fails its checks is rebuilt by reading the chunks when
  // they are of a fixed size (laz_chunk_scan_test.cpp); these are the
  // table decoder's own checks, and a header whose count the chunks
  // disagree with.
  const auto w = write_cloud(2500, 1000);
  const std::uint64_t table_at = w.result.chunk_table_offset;
  const std::span<const std::uint8_t> table(w.file.data() + table_at, w.file.size() - table_at);
  const auto decode = [&](std::span<const std::uint8_t> bytes, std::uint64_t points) {
    return decode_laz_chunk_table(bytes, Written::kDataOffset + 8, table_at, points, 1000, "bad.laz");
  };
  CHECK(decode(table, 2500).sizes == reader_of(w.file, 2500, w.result.vlr).chunks().sizes);
  SECTION("table offset past the file") {
    auto bad = w.file;
    store_le<std::int64_t>(bad.data() + Written::kDataOffset, static_cast<std::int64_t>(bad.size() + 100));
    CHECK(error_of([&] { read_laz_chunk_table(*memory_source(bad, "bad.laz"), Written::kDataOffset, 2500, 1000,
                                              bad.size()); }).code() == ErrorCode::Corrupted);
  }
  SECTION("table offset never written") {
    auto bad = w.file;
    store_le<std::int64_t>(bad.data() + Written::kDataOffset, static_cast<std::int64_t>(Written::kDataOffset));
    CHECK(error_of([&] { read_laz_chunk_table(*memory_source(bad, "bad.laz"), Written::kDataOffset, 2500, 1000,
                                              bad.size()); }).code() == ErrorCode::Corrupted);
  }
  SECTION("chunk count disagrees with the point count") {
    std::vector<std::uint8_t> bad(table.begin(), table.end());
    store_le<std::uint32_t>(bad.data() + 4, 7);
    CHECK(error_of([&] { decode(bad, 2500); }).code() == ErrorCode::Corrupted);
    CHECK(error_of([&] { decode(table, 3100); }).code() == ErrorCode::Corrupted);
    // Through the reader: the chunks read in sequence do not end where
    // the table starts, or run out.
    auto e = error_of([&] { reader_of(w.file, 2000, w.result.vlr); });
    CHECK(e.code() == ErrorCode::Corrupted);
    CHECK_THAT(e.what(), Catch::Contains("bad.laz") && Catch::Contains("chunk 1"));
    e = error_of([&] { reader_of(w.file, 3100, w.result.vlr); });
    CHECK_THAT(e.what(), Catch::Contains("bad.laz") && Catch::Contains("chunk 2"));
  }
  SECTION("a count within the table's chunks, off by a few points, names the last chunk") {
    for (std::size_t points : {2400u, 2600u}) {
      auto reader = reader_of(w.file, points, w.result.vlr);
      const auto e = error_of([&] { read_all(reader); });
      CHECK(e.code() == ErrorCode::Corrupted);
      CHECK_THAT(e.what(), Catch::Contains("bad.laz") && Catch::Contains("chunk 2"));
    }
  }
  SECTION("version") {
    std::vector<std::uint8_t> bad(table.begin(), table.end());
    store_le<std::uint32_t>(bad.data(), 1);
    CHECK(error_of([&] { decode(bad, 2500); }).code() == ErrorCode::VersionUnsupported);
  }
  SECTION("sizes past the table") {
    const std::vector<std::uint64_t> sizes{100, 100, 1u << 30}, counts{1000, 1000, 500};
    const auto t = encode_laz_chunk_table(sizes, counts, false);
    const auto e = error_of([&] { decode(t, 2500); });
    CHECK(e.code() == ErrorCode::Corrupted);
    CHECK_THAT(e.what(), Catch::Contains("chunk 2"));
  }
  SECTION("variable chunk counts must sum to the header's") {
    const std::vector<std::uint64_t> sizes{100, 100}, counts{10, 20};
    const auto t = encode_laz_chunk_table(sizes, counts, true);
    const auto ok = decode_laz_chunk_table(t, 8, 1000, 30, kVariableChunkSize, "v.laz");
    CHECK(ok.point_counts == counts);
    CHECK(ok.offsets == std::vector<std::uint64_t>{8, 108});
    CHECK(error_of([&] { decode_laz_chunk_table(t, 8, 1000, 31, kVariableChunkSize, "v.laz"); }).code() ==
          ErrorCode::Corrupted);
  }
  SECTION("offset -1: the table offset is in the file's last 8 bytes") {
    auto moved = w.file;
    store_le<std::int64_t>(moved.data() + Written::kDataOffset, -1);
    std::uint8_t tail[8];
    store_le<std::int64_t>(tail, static_cast<std::int64_t>(table_at));
    moved.insert(moved.end(), tail, tail + 8);
    auto reader = reader_of(moved, 2500, w.result.vlr);
    CHECK(reader.notes().empty());
    CHECK(read_all(reader) == w.records);
  }
}

TEST_CASE("laz VLR: unknown items, versions and inconsistent layouts", "[laz][errors]") {
  const auto good = encode_laz_vlr(default_laz_vlr(3, 34));
  CHECK(decode_laz_vlr(good, 3, 34, "v.laz").items.size() == 3);
  auto with_version = [&](std::size_t item, std::uint16_t version) {
    auto b = good;
    store_le<std::uint16_t>(b.data() + 34 + 6 * item + 4, version);
    return b;
  };
  auto e = error_of([&] { decode_laz_vlr(with_version(1, 9), 3, 34, "v.laz"); });
  CHECK(e.code() == ErrorCode::VersionUnsupported);
  CHECK_THAT(e.what(), Catch::Contains("v.laz") && Catch::Contains("GPSTIME11"));
  CHECK(decode_laz_vlr(with_version(0, 1), 3, 34, "v.laz").items[0].version == 1);
  // Item type unknown.
  auto b = good;
  store_le<std::uint16_t>(b.data() + 34, 77);
  CHECK(error_of([&] { decode_laz_vlr(b, 3, 34, "v.laz"); }).code() == ErrorCode::VersionUnsupported);
  // Compressor and coder unknown.
  b = good;
  store_le<std::uint16_t>(b.data(), 9);
  CHECK(error_of([&] { decode_laz_vlr(b, 3, 34, "v.laz"); }).code() == ErrorCode::VersionUnsupported);
  b = good;
  store_le<std::uint16_t>(b.data() + 2, 1);
  CHECK(error_of([&] { decode_laz_vlr(b, 3, 34, "v.laz"); }).code() == ErrorCode::VersionUnsupported);
  // Items of another point format, another record length.
  CHECK(error_of([&] { decode_laz_vlr(good, 1, 28, "v.laz"); }).code() == ErrorCode::Corrupted);
  CHECK(error_of([&] { decode_laz_vlr(good, 3, 40, "v.laz"); }).code() == ErrorCode::Corrupted);
  // Extra bytes after the standard items.
  const auto extra = encode_laz_vlr(default_laz_vlr(3, 40));
  CHECK(decode_laz_vlr(extra, 3, 40, "v.laz").items.back() == LazItem{ItemType::Byte, 6, 2});
  // Cut short.
  CHECK(error_of([&] { decode_laz_vlr(std::span(good).first(20), 3, 34, "v.laz"); }).code() == ErrorCode::Truncated);
  CHECK(error_of([&] { decode_laz_vlr(std::span(good).first(good.size() - 1), 3, 34, "v.laz"); }).code() ==
        ErrorCode::Corrupted);
}

TEST_CASE("laz pointwise (unchunked) files are one stream from the point data start", "[laz][errors]") {
  const auto w = write_cloud(1200, 100000);
  LazVlr vlr = w.result.vlr;
  vlr.compressor = LazCompressor::Pointwise;
  // The same chunk without the table offset before it and the table after.
  std::vector<std::uint8_t> file(Written::kDataOffset, 0);
  const auto chunk = encode_pointwise_chunk(vlr.items, w.records, 1200);
  file.insert(file.end(), chunk.begin(), chunk.end());
  auto reader = reader_of(file, 1200, vlr);
  CHECK(reader.chunks().size() == 1);
  CHECK(read_all(reader) == w.records);
  // Too few bytes for its points: Corrupted.
  file.resize(file.size() / 2);
  auto cut = reader_of(file, 1200, vlr);
  CHECK(error_of([&] { read_all(cut); }).code() == ErrorCode::Corrupted);
}

TEST_CASE("laz writer refuses wave packets and bad chunk sizes", "[laz][errors]") {
  const auto sink = [](std::span<const std::uint8_t>) {};
  CHECK(error_of([&] { LazRecordWriter(4, 57, sink); }).code() == ErrorCode::VersionUnsupported);
  CHECK(error_of([&] { LazRecordWriter(3, 34, sink, 0, 0); }).code() == ErrorCode::InvalidArgument);
  CHECK(error_of([&] { LazRecordWriter(3, 20, sink); }).code() == ErrorCode::InvalidArgument);
}

TEST_CASE("laz pointwise codecs round trip extra bytes and every format 0-3", "[laz][errors]") {
  for (std::uint8_t format : {0, 1, 2, 3}) {
    for (std::uint16_t extra : {0, 3}) {
      CAPTURE(int(format), extra);
      const std::uint16_t lengths[] = {20, 28, 26, 34};
      const std::uint16_t length = static_cast<std::uint16_t>(lengths[format] + extra);
      const LazVlr vlr = default_laz_vlr(format, length);
      std::vector<std::uint8_t> records(3000 * std::size_t{length});
      std::uint32_t s = 1;
      for (auto& byte : records) {
        s = s * 1103515245u + 12345u;
        byte = static_cast<std::uint8_t>((s >> 16) & ((s >> 28) ? 0x03 : 0xFF));
      }
      const auto chunk = encode_pointwise_chunk(vlr.items, records, 3000);
      std::vector<std::uint8_t> back(records.size());
      decode_pointwise_chunk(vlr.items, chunk, 3000, back, {"gen", 0, 0});
      CHECK(back == records);
    }
  }
}

}  // namespace sspc::io::laz
