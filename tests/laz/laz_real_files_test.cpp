// LAZ files written by LASzip against the same points uncompressed: every
// record decodes to the LAS file's bytes; re-encoding them gives a file
// that decodes back identically, at about LASzip's size.
#include <catch2/catch.hpp>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>

#include "io/byte_source.hpp"
#include "io/laz/laz_record_reader.hpp"
#include "io/laz/laz_record_writer.hpp"
#include "io/laz/laz_vlr.hpp"
#include "laz_test_support.hpp"

namespace sspc::io::laz {
namespace {

using test::have_shared;
using test::LasFileInfo;
using test::parse_las;
using test::shared_las;

struct Pair {
  const char* laz;
  const char* las;
};

// CPU seconds of the process (all threads): the wall clock alone misleads
// on a shared machine.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::vector<std::uint8_t> decode_all(LazRecordReader& reader) {
  std::vector<std::uint8_t> out(reader.point_count() * reader.record_length());
  std::size_t done = 0;
  // An odd block size crosses chunk boundaries inside blocks.
  const std::size_t block = 7777;
  while (true) {
    const std::size_t n = reader.read(std::span<std::uint8_t>(out).subspan(done * reader.record_length()), block);
    if (n == 0) break;
    done += n;
  }
  REQUIRE(done == reader.point_count());
  return out;
}

LazRecordReader open_reader(const LasFileInfo& laz, const std::string& name) {
  const LazVlr vlr = decode_laz_vlr(laz.laszip_vlr, laz.point_format, laz.record_length, name);
  auto source = memory_source(laz.bytes, name);
  return LazRecordReader(source, laz.point_data_offset, laz.point_count, laz.record_length, laz.point_format, vlr);
}

std::span<const std::uint8_t> las_records(const LasFileInfo& las) {
  return std::span<const std::uint8_t>(las.bytes).subspan(las.point_data_offset, las.point_count * las.record_length);
}

}  // namespace

TEST_CASE("laz files decode to the records of their LAS pairs", "[laz][real]") {
  // The last pair is LASzip 1.2's output (one pointwise stream, items
  // version 1), PDAL's test/data/laz file; it is skipped where absent.
  for (const Pair pair : {Pair{"simple.laz", "simple.las"}, Pair{"autzen_trim.laz", "autzen_trim.las"},
                          Pair{"lone-star.laz", "lone-star.las"},
                          Pair{"simple-laszip-compressor-version-1.2r0.laz", "simple.las"}}) {
    CAPTURE(pair.laz);
    if (!have_shared(pair.laz) || !have_shared(pair.las)) {
      WARN("skipped: " << shared_las(pair.laz) << " not present");
      continue;
    }
    const auto laz = parse_las(shared_las(pair.laz));
    const auto las = parse_las(shared_las(pair.las));
    REQUIRE(laz.compressed);
    REQUIRE(laz.point_format == las.point_format);
    REQUIRE(laz.record_length == las.record_length);
    REQUIRE(laz.point_count == las.point_count);
    auto reader = open_reader(laz, pair.laz);
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    const auto records = decode_all(reader);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double c = cpu_seconds() - c0;
    std::printf("%s: %zu chunks, %llu points decoded in %.3f s wall (%.2f M points/s), %.3f s CPU (%.2f M points/CPU s)\n",
                pair.laz, reader.chunks().size(), static_cast<unsigned long long>(laz.point_count), s,
                static_cast<double>(laz.point_count) / s / 1e6, c, static_cast<double>(laz.point_count) / c / 1e6);
    const auto want = las_records(las);
    REQUIRE(records.size() == want.size());
    std::size_t first_bad = records.size();
    for (std::size_t i = 0; i < records.size(); ++i) {
      if (records[i] != want[i]) {
        first_bad = i;
        break;
      }
    }
    INFO("first differing byte " << first_bad << " (record " << first_bad / las.record_length << ", byte "
                                 << first_bad % las.record_length << ")");
    CHECK(first_bad == records.size());

    // One chunk alone equals that chunk within the whole decode.
    const std::size_t last = reader.chunks().size() - 1;
    std::vector<std::uint8_t> alone;
    reader.decode_chunk(last, alone);
    const std::size_t from = reader.chunks().first_points[last] * las.record_length;
    CHECK(std::memcmp(alone.data(), records.data() + from, alone.size()) == 0);
  }
}

TEST_CASE("laz writer round trips real records at LASzip's size", "[laz][real]") {
  for (const Pair pair : {Pair{"simple.laz", "simple.las"}, Pair{"autzen_trim.laz", "autzen_trim.las"},
                          Pair{"lone-star.laz", "lone-star.las"}}) {
    CAPTURE(pair.las);
    if (!have_shared(pair.laz) || !have_shared(pair.las)) {
      WARN("skipped: " << shared_las(pair.las) << " not present");
      continue;
    }
    const auto las = parse_las(shared_las(pair.las));
    const auto laz = parse_las(shared_las(pair.laz));
    const auto records = las_records(las);
    // A file of the LAS header bytes, then the LAZ point data.
    std::vector<std::uint8_t> file(las.bytes.begin(), las.bytes.begin() + las.point_data_offset);
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    LazRecordWriter writer(las.point_format, las.record_length,
                           [&](std::span<const std::uint8_t> b) { file.insert(file.end(), b.begin(), b.end()); },
                           las.point_data_offset);
    const std::size_t block = 10007;
    for (std::size_t at = 0; at < las.point_count; at += block) {
      const std::size_t n = std::min<std::size_t>(block, las.point_count - at);
      writer.write(records.subspan(at * las.record_length, n * las.record_length), n);
    }
    const auto result = writer.finish();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double c = cpu_seconds() - c0;
    store_le<std::int64_t>(file.data() + las.point_data_offset, static_cast<std::int64_t>(result.chunk_table_offset));
    const std::size_t ours = file.size() - las.point_data_offset;
    const std::size_t theirs = laz.bytes.size() - laz.point_data_offset;
    std::printf("%s: encoded %llu points in %.3f s wall (%.2f M points/s), %.3f s CPU (%.2f M points/CPU s), "
                "point data %zu B vs LASzip %zu B (%+.2f %%)\n",
                pair.las, static_cast<unsigned long long>(las.point_count), s,
                static_cast<double>(las.point_count) / s / 1e6, c, static_cast<double>(las.point_count) / c / 1e6,
                ours, theirs,
                100.0 * (static_cast<double>(ours) / static_cast<double>(theirs) - 1.0));
    CHECK(static_cast<double>(ours) <= 1.03 * static_cast<double>(theirs));
    // Items version 2 in chunks of 50,000 are what LASzip wrote these files
    // with: past the 8-byte table offset, the point data is the same bytes.
    CHECK(std::equal(file.begin() + las.point_data_offset + 8, file.end(),
                     laz.bytes.begin() + laz.point_data_offset + 8, laz.bytes.end()));
    CHECK(result.point_count == las.point_count);

    auto source = memory_source(file, "written.laz");
    LazRecordReader reader(source, las.point_data_offset, las.point_count, las.record_length, las.point_format,
                           result.vlr);
    const auto back = decode_all(reader);
    CHECK(std::equal(back.begin(), back.end(), records.begin(), records.end()));
    // The VLR survives its own encoding.
    CHECK(decode_laz_vlr(encode_laz_vlr(result.vlr), las.point_format, las.record_length, "x") == result.vlr);
  }
}

// Writes the records of the shared file `name` with LazRecordWriter and
// reads them back.
void check_write_round_trip(const std::string& name) {
  CAPTURE(name);
  const auto las = parse_las(shared_las(name));
  const auto records = las_records(las);
  std::vector<std::uint8_t> file(las.point_data_offset, 0);
  LazRecordWriter writer(las.point_format, las.record_length,
                         [&](std::span<const std::uint8_t> b) { file.insert(file.end(), b.begin(), b.end()); },
                         las.point_data_offset);
  writer.write(records, las.point_count);
  const auto result = writer.finish();
  store_le<std::int64_t>(file.data() + las.point_data_offset, static_cast<std::int64_t>(result.chunk_table_offset));
  LazRecordReader reader(memory_source(file, name + ".laz"), las.point_data_offset, las.point_count, las.record_length,
                         las.point_format, result.vlr);
  const auto back = decode_all(reader);
  CHECK(std::equal(back.begin(), back.end(), records.begin(), records.end()));
}

TEST_CASE("laz writer round trips extra bytes, and formats 6-10 through the layered codec", "[laz][real]") {
  for (const char* file : {"extrabytes.las", "autzen_trim_7.las", "test1_4.las"}) {
    if (!have_shared(file)) {
      WARN("skipped: " << shared_las(file) << " not present");
      continue;
    }
    check_write_round_trip(file);
  }
  CHECK(default_laz_vlr(3, 61).items.back() == LazItem{ItemType::Byte, 27, 2});
}

}  // namespace sspc::io::laz
