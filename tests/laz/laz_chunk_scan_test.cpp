// LAZ whose chunk table is missing or unusable: with chunks of a fixed
// size they are found by reading them in sequence (the same records, and
// a note that says so); with chunks of variable size the reader refuses,
// naming the file.
#include <catch2/catch.hpp>

#include <string>

#include "io/laz/laz_chunk_table.hpp"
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

void set_table_offset(std::vector<std::uint8_t>& file, std::int64_t offset) {
  store_le<std::int64_t>(file.data() + Written::kDataOffset, offset);
}

// Reads `file` as the cloud `w` and checks it comes back whole, its table
// rebuilt with a note.
void check_rebuilt(const Written& w, const std::vector<std::uint8_t>& file, std::size_t points) {
  const auto as_written = reader_of(w.file, points, w.result.vlr).chunks();
  auto reader = reader_of(file, points, w.result.vlr);
  REQUIRE(reader.notes().size() == 1);
  CHECK_THAT(reader.notes()[0], Catch::Contains("bad.laz") && Catch::Contains("rebuilt by reading the"));
  CHECK(reader.chunks().offsets == as_written.offsets);
  CHECK(reader.chunks().sizes == as_written.sizes);
  CHECK(reader.chunks().point_counts == as_written.point_counts);
  CHECK(reader.chunks().first_points == as_written.first_points);
  CHECK(read_all(reader) == w.records);
}

}  // namespace

TEST_CASE("laz without its chunk table: fixed-size chunks are read in sequence", "[laz][scan]") {
  const auto w = write_cloud(2500, 1000);
  CHECK(reader_of(w.file, 2500, w.result.vlr).notes().empty());
  auto bad = w.file;
  SECTION("offset -1 and none at the file's end") {
    set_table_offset(bad, -1);
    check_rebuilt(w, bad, 2500);
  }
  SECTION("offset still the point data start: the writer stopped early") {
    set_table_offset(bad, static_cast<std::int64_t>(Written::kDataOffset));
    check_rebuilt(w, bad, 2500);
  }
  SECTION("offset past the file") {
    set_table_offset(bad, static_cast<std::int64_t>(bad.size() + 100));
    check_rebuilt(w, bad, 2500);
  }
  SECTION("the table cut off") {
    bad.resize(w.result.chunk_table_offset);
    check_rebuilt(w, bad, 2500);
  }
  SECTION("a chunk count that disagrees with the points") {
    store_le<std::uint32_t>(bad.data() + w.result.chunk_table_offset + 4, 7);
    check_rebuilt(w, bad, 2500);
  }
  SECTION("an unknown table version") {
    store_le<std::uint32_t>(bad.data() + w.result.chunk_table_offset, 1);
    check_rebuilt(w, bad, 2500);
  }
  SECTION("sizes past the table") {
    bad.resize(w.result.chunk_table_offset);
    const std::vector<std::uint64_t> sizes{100, 100, 1u << 30}, counts{1000, 1000, 500};
    const auto t = encode_laz_chunk_table(sizes, counts, false);
    bad.insert(bad.end(), t.begin(), t.end());
    check_rebuilt(w, bad, 2500);
  }
}

TEST_CASE("laz chunks of one point, and a last chunk of one, are found without the table", "[laz][scan]") {
  for (const auto& [points, chunk] : {std::pair<std::size_t, std::uint32_t>{7, 1}, {2001, 1000}}) {
    CAPTURE(points, chunk);
    const auto w = write_cloud(points, chunk);
    auto bad = w.file;
    set_table_offset(bad, -1);
    check_rebuilt(w, bad, points);
  }
}

TEST_CASE("laz without its chunk table: what reading in sequence cannot fix is an error naming the chunk",
          "[laz][scan]") {
  const auto w = write_cloud(2500, 1000);
  SECTION("a corrupted chunk") {
    auto bad = w.file;
    set_table_offset(bad, -1);
    const auto table = reader_of(w.file, 2500, w.result.vlr).chunks();
    for (std::size_t k = 0; k < 8; ++k) bad[table.offsets[1] + Written::kLength + 300 + k] ^= 0xFF;
    const auto e = error_of([&] {
      auto reader = reader_of(bad, 2500, w.result.vlr);
      read_all(reader);
    });
    CHECK((e.code() == ErrorCode::Corrupted || e.code() == ErrorCode::Truncated));
    CHECK_THAT(e.what(), Catch::Contains("bad.laz") && (Catch::Contains("chunk 1") || Catch::Contains("chunk 2")));
  }
  SECTION("the file cut inside the last chunk") {
    const auto table = reader_of(w.file, 2500, w.result.vlr).chunks();
    std::vector<std::uint8_t> cut(w.file.begin(), w.file.begin() + static_cast<std::ptrdiff_t>(table.offsets[2] + 40));
    const auto e = error_of([&] { reader_of(cut, 2500, w.result.vlr); });
    CHECK((e.code() == ErrorCode::Corrupted || e.code() == ErrorCode::Truncated));
    CHECK_THAT(e.what(), Catch::Contains("bad.laz") && Catch::Contains("chunk 2") &&
                             Catch::Contains("reading the chunks in sequence"));
  }
  SECTION("a header point count below the chunks' where the table stands") {
    // 2000 points need 2 chunks, the table has 3: the two end before it.
    const auto e = error_of([&] { reader_of(w.file, 2000, w.result.vlr); });
    CHECK(e.code() == ErrorCode::Corrupted);
    CHECK_THAT(e.what(), Catch::Contains("bad.laz") && Catch::Contains("chunk 1") &&
                             Catch::Contains("point count disagrees with the chunks"));
  }
  SECTION("a header point count above the chunks'") {
    // 3100 points: chunk 2 should hold 1000, it holds 500.
    const auto e = error_of([&] { reader_of(w.file, 3100, w.result.vlr); });
    CHECK((e.code() == ErrorCode::Corrupted || e.code() == ErrorCode::Truncated));
    CHECK_THAT(e.what(), Catch::Contains("bad.laz") && Catch::Contains("chunk 2") &&
                             Catch::Contains("reading the chunks in sequence"));
  }
}

TEST_CASE("laz chunks of variable size without their table are an error", "[laz][scan]") {
  const auto w = write_cloud(2500, 1000);
  const auto fixed = reader_of(w.file, 2500, w.result.vlr).chunks();
  // The same chunks as a variable-size file: its table lists the counts.
  LazVlr vlr = w.result.vlr;
  vlr.chunk_size = kVariableChunkSize;
  std::vector<std::uint8_t> file(w.file.begin(), w.file.begin() + static_cast<std::ptrdiff_t>(w.result.chunk_table_offset));
  const auto table = encode_laz_chunk_table(fixed.sizes, fixed.point_counts, true);
  file.insert(file.end(), table.begin(), table.end());
  {
    auto reader = reader_of(file, 2500, vlr);
    CHECK(read_all(reader) == w.records);
  }
  set_table_offset(file, -1);
  const auto e = error_of([&] { reader_of(file, 2500, vlr); });
  CHECK((e.code() == ErrorCode::Corrupted || e.code() == ErrorCode::Truncated));
  CHECK_THAT(e.what(), Catch::Contains("bad.laz") && Catch::Contains("vary in size"));
}

TEST_CASE("laz files of LASzip with their table offset lost read the same", "[laz][scan][real]") {
  for (const char* file : {"lone-star.laz", "autzen_trim.laz", "simple.laz"}) {
    if (!test::have_shared(file)) {
      WARN("skipped: " << test::shared_las(file) << " not present");
      continue;
    }
    CAPTURE(file);
    const auto laz = test::parse_las(test::shared_las(file));
    const LazVlr vlr = decode_laz_vlr(laz.laszip_vlr, laz.point_format, laz.record_length, file);
    auto read = [&](const std::vector<std::uint8_t>& bytes, std::vector<std::string>& notes) {
      LazRecordReader reader(memory_source(bytes, file), laz.point_data_offset, laz.point_count, laz.record_length,
                             laz.point_format, vlr);
      notes = reader.notes();
      return read_all(reader);
    };
    std::vector<std::string> notes;
    const auto with_table = read(laz.bytes, notes);
    CHECK(notes.empty());
    auto lost = laz.bytes;
    store_le<std::int64_t>(lost.data() + laz.point_data_offset, -1);
    CHECK(read(lost, notes) == with_table);
    CHECK(notes.size() == 1);
  }
}

TEST_CASE("laz layered chunks of a fixed size are found without the table too", "[laz][scan][real]") {
  const char* name = "autzen_trim_7.las";
  if (!test::have_shared(name)) {
    WARN("skipped: " << test::shared_las(name) << " not present");
    return;
  }
  const auto las = test::parse_las(test::shared_las(name));
  const std::span<const std::uint8_t> records(las.bytes.data() + las.point_data_offset,
                                              las.point_count * las.record_length);
  // Point format 7 in chunks of 20,000: six chunks, the last of 10,000.
  std::vector<std::uint8_t> file(las.point_data_offset, 0);
  LazRecordWriter writer(las.point_format, las.record_length,
                         [&](std::span<const std::uint8_t> b) { file.insert(file.end(), b.begin(), b.end()); },
                         las.point_data_offset, 20000);
  writer.write(records, las.point_count);
  const auto result = writer.finish();
  REQUIRE(result.vlr.compressor == LazCompressor::LayeredChunked);
  store_le<std::int64_t>(file.data() + las.point_data_offset, -1);
  LazRecordReader reader(memory_source(file, "layered.laz"), las.point_data_offset, las.point_count,
                         las.record_length, las.point_format, result.vlr);
  REQUIRE(reader.notes().size() == 1);
  CHECK(reader.chunks().size() == 6);
  CHECK(reader.chunks().table_offset == result.chunk_table_offset);
  const auto back = read_all(reader);
  CHECK(std::equal(back.begin(), back.end(), records.begin(), records.end()));
}

}  // namespace sspc::io::laz
