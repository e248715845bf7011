// Resumable compression: a run stopped part way leaves its journal and no
// output; the next run with --resume takes the finished tiles from the
// journal, codes the rest and writes the same bytes as a run never
// stopped. A journal of another job, a record cut short or a damaged one
// only cost the tiles they held.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "error/error.hpp"
#include "streaming/compressor.hpp"
#include "streaming/job_journal.hpp"
#include "streaming/tile_coding.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::streaming::CompressionReport;
using sspc::streaming::CompressOptions;
using sspc::streaming::JobJournal;

constexpr double kSigma = 0.1;
constexpr std::uint64_t kTilePoints = 4000;  // about ten tiles of the 40,000 points

struct Stop : std::runtime_error {
  Stop() : std::runtime_error("stopped by the test") {}
};

struct ResumeFixture {
  sspc::test::ScratchDir dir{"resume"};
  std::string input = dir.file("in.ply");
  std::string temp = dir.file("tmp");

  ResumeFixture() {
    sspc::test::write_ply(input, sspc::test::make_relief(200, kSigma, 302).noisy);
    std::filesystem::create_directory(temp);
  }

  CompressOptions options(const std::string& out) const {
    CompressOptions o;
    o.inputs = {input};
    o.output = dir.file(out);
    o.temp_dir = temp;
    o.threads = 2;
    o.tile_points = kTilePoints;
    o.codec.error = kSigma;
    o.resume = true;
    return o;
  }

  // A resumable run stopped once `tiles` tiles are written.
  void stop_after(CompressOptions o, std::uint64_t tiles) const {
    o.progress = [tiles](const sspc::streaming::ProgressEvent& e) {
      if (std::string(e.stage) == "coding" && e.tiles_done >= tiles) throw Stop();
    };
    REQUIRE_THROWS_AS(sspc::streaming::compress_file(o), Stop);
    REQUIRE_FALSE(std::filesystem::exists(o.output));
    REQUIRE(std::filesystem::exists(o.output + ".journal"));
  }
};

std::uintmax_t size_of(const std::string& path) { return std::filesystem::file_size(path); }

}  // namespace

TEST_CASE("a stopped run resumed gives the bytes of a run never stopped", "[streaming][resume]") {
  const ResumeFixture f;
  CompressOptions plain = f.options("plain.sspc");
  plain.resume = false;
  const CompressionReport whole = sspc::streaming::compress_file(plain);
  REQUIRE(whole.tiles >= 6);
  CHECK_FALSE(std::filesystem::exists(plain.output + ".journal"));

  const CompressOptions o = f.options("resumed.sspc");
  f.stop_after(o, 3);
  const CompressionReport resumed = sspc::streaming::compress_file(o);
  CHECK(sspc::test::same_file_bytes(plain.output, o.output));
  // The tiles written before the stop, and perhaps some coded ahead of it.
  CHECK(resumed.resumed_tiles >= 3);
  CHECK(resumed.resumed_tiles < resumed.tiles);
  CHECK(resumed.seeds == whole.seeds);
  CHECK(resumed.direct_points == whole.direct_points);
  CHECK(resumed.stream_bytes == whole.stream_bytes);
  CHECK(JobJournal::parts(o.output).empty());
  CHECK(std::filesystem::is_empty(f.temp));

  SECTION("a resumable run with no journal to resume from is a plain run") {
    const CompressOptions again = f.options("again.sspc");
    CHECK(sspc::streaming::compress_file(again).resumed_tiles == 0);
    CHECK(sspc::test::same_file_bytes(plain.output, again.output));
  }
}

TEST_CASE("a journal of another job is not used", "[streaming][resume]") {
  const ResumeFixture f;
  CompressOptions plain = f.options("plain.sspc");
  plain.resume = false;
  sspc::streaming::compress_file(plain);
  CompressOptions other = f.options("out.sspc");
  other.codec.error = 2 * kSigma;  // other parameters, other tiles
  f.stop_after(other, 3);
  const CompressionReport r = sspc::streaming::compress_file(f.options("out.sspc"));
  CHECK(r.resumed_tiles == 0);
  bool noted = false;
  for (const std::string& n : r.notes) noted = noted || n.find("journal of another job") != std::string::npos;
  CHECK(noted);
  CHECK(sspc::test::same_file_bytes(plain.output, f.dir.file("out.sspc")));
}

TEST_CASE("a journal cut short or damaged costs only the tiles it held", "[streaming][resume]") {
  const ResumeFixture f;
  CompressOptions plain = f.options("plain.sspc");
  plain.resume = false;
  sspc::streaming::compress_file(plain);
  const CompressOptions o = f.options("out.sspc");
  f.stop_after(o, 4);
  const std::string journal = o.output + ".journal";
  const auto size = size_of(journal);
  SECTION("cut inside its last record, as a kill during a write leaves it") {
    std::filesystem::resize_file(journal, size - 5);
  }
  SECTION("a byte of its last record flipped") {
    std::fstream io(journal, std::ios::in | std::ios::out | std::ios::binary);
    io.seekg(static_cast<std::streamoff>(size - 3));
    const char c = static_cast<char>(io.get());
    io.seekp(static_cast<std::streamoff>(size - 3));
    io.put(static_cast<char>(c ^ 0x40));
  }
  const CompressionReport r = sspc::streaming::compress_file(o);
  CHECK(r.resumed_tiles >= 3);
  CHECK(sspc::test::same_file_bytes(plain.output, o.output));
  CHECK(JobJournal::parts(o.output).empty());
}

TEST_CASE("journal parts: records read back from every part, checked", "[streaming][resume]") {
  const sspc::test::ScratchDir dir("journal");
  const std::string out = dir.file("scene.sspc");
  const std::vector<std::uint8_t> a{1, 2, 3}, b(1000, 7);
  {
    JobJournal j0(out, 42, 0);
    JobJournal j2(out, 42, 2);
    CHECK(j0.held() == 0);
    j0.record(5, a);
    j2.record(9, b);
  }
  CHECK(JobJournal::parts(out) == std::vector<std::string>{out + ".journal", out + ".journal-2"});
  {
    // Another process count: part 1 is new, parts 0 and 2 are read.
    const JobJournal j1(out, 42, 1);
    CHECK(j1.held() == 2);
    CHECK(j1.read(5) == a);
    CHECK(j1.read(9) == b);
    CHECK_FALSE(j1.read(6));
  }
  {
    const JobJournal other(out, 43, 0);  // another job's key: part 0 started over
    CHECK(other.held() == 0);
    CHECK(other.notes().size() == 3);  // parts 0, 1 and 2
  }
  JobJournal::remove_all(out);
  CHECK(JobJournal::parts(out).empty());
}

TEST_CASE("a finished tile's record parses back to the tile, and a cut one is refused", "[streaming][resume]") {
  sspc::streaming::FinishedTile t;
  t.payload = {9, 8, 7, 6};
  t.attribute_section = {1};
  t.region_min = {-1.5, 2, 3};
  t.region_max = {4, 5.25, 6};
  t.own_points = 100;
  t.seeds = 7;
  t.direct_points = 3;
  t.swept_points = 1;
  t.uncovered = 2;
  t.stream_bytes[0] = 11;
  const std::vector<std::uint8_t> bytes = sspc::streaming::serialize_finished_tile(t);
  CHECK(sspc::streaming::parse_finished_tile(bytes, "t") == t);
  const std::vector<std::uint8_t> cut(bytes.begin(), bytes.end() - 1);
  try {
    sspc::streaming::parse_finished_tile(cut, "journal: tile 4");
    FAIL("a cut record parsed");
  } catch (const sspc::Error& e) {
    CHECK(e.code() == sspc::ErrorCode::Truncated);
    CHECK(std::string(e.what()).find("journal: tile 4") != std::string::npos);
  }
}
