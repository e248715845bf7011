// Salvage of containers whose tile index is unusable (docs/robustness.md,
// "Salvage of a cut file"): a file of 7 tiles cut at every frame boundary,
// inside the index and the footer, and at offsets inside every frame gives
// back exactly the tiles that lie wholly before the cut, with the points
// those tiles decode to from the intact file; so does a file whose footer
// alone is damaged, with every tile. For frames without attributes
// (version 5: their extent comes from the payload's head) and with them
// (version 6: a payload size and an attribute section with its checksum),
// and for kept points, whose payload head is measured another way.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "io/byte_source.hpp"
#include "io/container_format.hpp"
#include "io/container_reader.hpp"
#include "io/point_format.hpp"
#include "io/point_writer.hpp"
#include "streaming/compressor.hpp"
#include "streaming/container_check.hpp"
#include "streaming/decompressor.hpp"
#include "streaming/salvage.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::io::PointBlock;
using sspc::io::TileIndexEntry;
using sspc::streaming::DecompressOptions;

// The fewest tiles a fixture's file holds: enough for cuts before, inside
// and after the middle tiles (the count follows the halo the probe gives).
constexpr std::size_t kTiles = 6;

enum class Coding { Patches, KeptPoints };

std::vector<sspc::io::AttributeField> salvage_fields() {
  return {sspc::io::make_attribute_field("intensity", sspc::io::ScalarType::U16),
          sspc::io::make_attribute_field("classification", sspc::io::ScalarType::U8)};
}

PointBlock relief(int side, bool attributes) {
  PointBlock b;
  b.xyz = sspc::test::make_relief(side, 0.1, 515).noisy;
  if (!attributes) return b;
  b.set_attribute_fields(salvage_fields());
  b.attributes.resize(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double* p = &b.xyz[3 * i];
    b.attributes.set(0, i, std::clamp(900 + 30 * p[2], 0.0, 65535.0));
    b.attributes.set(1, i, p[0] > 55 + 10 * std::sin(p[1] / 9) ? 6 : 2);
  }
  return b;
}

bool same_points(const PointBlock& a, const PointBlock& b) {
  if (a.xyz != b.xyz || a.attributes.fields() != b.attributes.fields()) return false;
  for (std::size_t f = 0; f < a.attributes.field_count(); ++f)
    if (!std::ranges::equal(a.attributes.column(f), b.attributes.column(f))) return false;
  return true;
}

// A compressed relief of 7 tiles, its bytes, its index and each tile
// decoded alone from the intact file.
struct SalvageFixture {
  sspc::test::ScratchDir dir;
  std::string file = dir.file("intact.sspc");
  std::vector<std::uint8_t> bytes;
  std::vector<TileIndexEntry> frames;
  std::vector<PointBlock> tile_points;
  std::vector<sspc::io::AttributeField> fields;

  SalvageFixture(const std::string& tag, bool attributes, Coding coding = Coding::Patches) : dir(tag) {
    // Kept points decode every point of a tile, slower than patches: a
    // smaller cloud keeps the test quick.
    const bool kept = coding == Coding::KeptPoints;
    const PointBlock points = relief(kept ? 60 : 110, attributes);
    fields = points.attributes.fields();
    sspc::io::PointWriterOptions w;
    w.attributes = fields;
    w.double_precision = true;
    auto writer = sspc::io::open_point_writer(dir.file("in.ply"), w);
    writer->write(points);
    writer->commit();
    sspc::streaming::CompressOptions o;
    o.inputs = {dir.file("in.ply")};
    o.output = file;
    o.tile_points = kept ? 800 : 2800;  // 6 or 7 tiles of either relief
    o.codec.error = 0.1;
    o.threads = 2;
    if (kept) {
      o.keep_points = true;
      o.codec.error.reset();
      o.codec.max_error = 0.05;
    }
    sspc::streaming::compress_file(o);
    bytes = sspc::test::file_bytes(file);
    const auto reader = sspc::io::ContainerReader::open_file(file);
    for (std::size_t t = 0; t < reader.tile_count(); ++t) frames.push_back(reader.tile(t));
    for (std::size_t t = 0; t < frames.size(); ++t) {
      DecompressOptions one;
      one.tiles = std::vector<std::size_t>{t};
      tile_points.push_back(decode(file, one));
      CHECK(tile_points.back().size() > 100);
    }
  }

  PointBlock decode(const std::string& in, DecompressOptions o) const {
    o.input = in;
    o.output = dir.file("decoded.ply");
    o.threads = 2;
    std::filesystem::remove(o.output);
    sspc::streaming::decompress_file(o);
    return sspc::io::read_all(*sspc::io::open_point_reader(o.output));
  }

  std::uint64_t frames_begin() const { return frames.front().offset; }
  std::uint64_t frames_end() const { return frames.back().offset + frames.back().size; }
  // The tiles that lie wholly within the first `length` bytes.
  std::size_t whole_before(std::uint64_t length) const {
    return static_cast<std::size_t>(std::count_if(
        frames.begin(), frames.end(), [&](const TileIndexEntry& e) { return e.offset + e.size <= length; }));
  }
  PointBlock first_tiles(std::size_t k) const {
    PointBlock all;
    all.set_attribute_fields(fields);
    for (std::size_t t = 0; t < k; ++t) all.append_all(tile_points[t]);
    return all;
  }
  std::vector<std::uint8_t> cut(std::uint64_t length) const {
    return {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(length)};
  }
  std::string save(const std::vector<std::uint8_t>& b, const std::string& name) const {
    sspc::test::write_file(dir.file(name), std::string(b.begin(), b.end()));
    return dir.file(name);
  }
};

// Salvages `b` in memory: the tiles the scan recovered, as the reader then
// holds them.
std::vector<TileIndexEntry> scanned(const SalvageFixture& f, std::vector<std::uint8_t> b,
                                    sspc::streaming::SalvageReport* report = nullptr) {
  auto reader = sspc::io::ContainerReader::from_source_tolerating_index(
      sspc::io::memory_source(std::move(b), "cut.sspc"));
  REQUIRE_FALSE(reader.index_problem().empty());
  const auto context = sspc::streaming::decoding_context(reader);
  const auto r = sspc::streaming::salvage_tiles(reader, context);
  if (report) *report = r;
  std::vector<TileIndexEntry> tiles;
  for (std::size_t t = 0; t < reader.tile_count(); ++t) tiles.push_back(reader.tile(t));
  CHECK(r.tiles == tiles.size());
  CHECK(r.frames_begin == f.frames_begin());
  return tiles;
}

// As scanned, for a file with damaged frames: the reader's tiles, lost
// ones included (their reads refused).
std::vector<TileIndexEntry> scanned_with_lost(const SalvageFixture& f, std::vector<std::uint8_t> b,
                                              sspc::streaming::SalvageReport& report) {
  auto reader = sspc::io::ContainerReader::from_source_tolerating_index(
      sspc::io::memory_source(std::move(b), "damaged.sspc"));
  REQUIRE_FALSE(reader.index_problem().empty());
  report = sspc::streaming::salvage_tiles(reader, sspc::streaming::decoding_context(reader));
  CHECK(report.frames_begin == f.frames_begin());
  std::vector<TileIndexEntry> tiles;
  for (std::size_t t = 0; t < reader.tile_count(); ++t) {
    tiles.push_back(reader.tile(t));
    if (!reader.lost_reason(t).empty())
      CHECK(sspc::test::code_of([&] { reader.read_tile_payload(t); }) == sspc::ErrorCode::Corrupted);
  }
  return tiles;
}

// What a scanned tile must equal: the intact index's entry, but for the
// point count, which no frame carries.
std::vector<TileIndexEntry> expected_entries(const SalvageFixture& f, std::size_t k) {
  std::vector<TileIndexEntry> e(f.frames.begin(), f.frames.begin() + static_cast<std::ptrdiff_t>(k));
  for (TileIndexEntry& t : e) t.point_count = 0;
  return e;
}

// Cut lengths inside frame t: every one (its header, its payload, in
// version 6 its attribute section and checksum), or for a large frame its
// first and last 16 and about 64 between.
std::vector<std::uint64_t> cuts_inside(const SalvageFixture& f, std::size_t t) {
  const TileIndexEntry& e = f.frames[t];
  const std::uint64_t stride = e.size > 4096 ? e.size / 64 : 1;
  std::vector<std::uint64_t> at;
  for (std::uint64_t d = 1; d < e.size; d += d < 16 || e.size - d <= 16 ? 1 : stride) at.push_back(e.offset + d);
  return at;
}

void check_cuts_between_and_after_frames(const SalvageFixture& f) {
  REQUIRE(f.frames.size() >= kTiles);
  std::vector<std::uint64_t> lengths{f.frames_begin()};
  for (const TileIndexEntry& e : f.frames) lengths.push_back(e.offset + e.size);
  lengths.push_back(f.frames_end() + 1);                   // inside the index
  lengths.push_back(f.bytes.size() - 1);                   // inside the footer
  for (const std::uint64_t length : lengths) {
    const std::size_t k = f.whole_before(length);
    INFO("cut after " << length << " bytes: " << k << " tiles lie before it");
    const std::string cut = f.save(f.cut(length), "cut.sspc");
    DecompressOptions o;
    o.skip_corrupt = true;
    o.fail_after_salvage = false;
    if (k == 0) {
      // Nothing to salvage: refused, nothing written.
      o.input = cut;
      o.output = f.dir.file("none.ply");
      CHECK(sspc::test::code_of([&] { sspc::streaming::decompress_file(o); }) == sspc::ErrorCode::Corrupted);
      CHECK_FALSE(std::filesystem::exists(o.output));
      continue;
    }
    o.input = cut;
    o.output = f.dir.file("salvaged.ply");
    std::filesystem::remove(o.output);
    const auto report = sspc::streaming::decompress_file(o);
    CHECK(same_points(sspc::io::read_all(*sspc::io::open_point_reader(o.output)), f.first_tiles(k)));
    REQUIRE(report.salvage);
    CHECK(report.salvage->tiles == k);
    CHECK(report.tiles == k);
    CHECK(report.salvage->frames_end == f.frames[k - 1].offset + f.frames[k - 1].size);
    CHECK_FALSE(report.salvage->index_problem.empty());
  }
}

void check_cuts_inside_frames(const SalvageFixture& f) {
  for (std::size_t t = 0; t < f.frames.size(); ++t) {
    for (const std::uint64_t length : cuts_inside(f, t)) {
      INFO("cut inside tile " << t << "'s frame after " << length << " bytes");
      sspc::streaming::SalvageReport report;
      CHECK(scanned(f, f.cut(length), &report) == expected_entries(f, t));
      CHECK(report.stop_reason.find("tile " + std::to_string(t)) != std::string::npos);
    }
    // One cut per frame decodes all the way, as the command line does.
    const std::uint64_t mid = f.frames[t].offset + f.frames[t].size / 2;
    if (t == 0) continue;  // nothing recovered: see the boundary cuts
    DecompressOptions o;
    o.skip_corrupt = true;
    o.fail_after_salvage = false;
    CHECK(same_points(f.decode(f.save(f.cut(mid), "mid.sspc"), o), f.first_tiles(t)));
  }
}

}  // namespace

TEST_CASE("salvage: a file without attributes cut anywhere gives back the tiles before the cut",
          "[streaming][salvage]") {
  const SalvageFixture f("salvage-v5", false);
  REQUIRE(f.bytes[8] == 5);  // version 5 frames: no payload size
  check_cuts_between_and_after_frames(f);
  check_cuts_inside_frames(f);
}

TEST_CASE("salvage: a file with attributes cut anywhere gives back the tiles before the cut",
          "[streaming][salvage][attributes]") {
  const SalvageFixture f("salvage-v6", true);
  REQUIRE(f.bytes[8] == 6);
  check_cuts_between_and_after_frames(f);
  check_cuts_inside_frames(f);
}

TEST_CASE("salvage: a damaged footer or index loses no tile and the run still fails",
          "[streaming][salvage]") {
  const SalvageFixture f("salvage-footer", true);
  REQUIRE(f.frames.size() >= kTiles);
  DecompressOptions whole;
  const PointBlock full = f.decode(f.file, whole);
  for (const std::size_t at : {f.bytes.size() - 2, f.bytes.size() - 16, f.frames_end() + 40}) {
    INFO("byte " << at << " damaged (footer magic, index checksum, an index entry)");
    std::vector<std::uint8_t> b = f.bytes;
    b[at] ^= 0x21;
    const std::string bad = f.save(b, "bad.sspc");
    CHECK(scanned(f, b) == expected_entries(f, f.frames.size()));

    DecompressOptions o;
    o.skip_corrupt = true;
    o.input = bad;
    o.output = f.dir.file("salvaged.ply");
    std::filesystem::remove(o.output);
    // By default the run fails after writing what it recovered.
    std::string message;
    try {
      sspc::streaming::decompress_file(o);
    } catch (const sspc::Error& e) {
      CHECK(e.code() == sspc::ErrorCode::Corrupted);
      message = e.what();
    }
    const std::size_t n = f.frames.size();
    CHECK(message.find("recovered " + std::to_string(n) + " tiles (tiles 0 to " + std::to_string(n - 1) + ")") !=
          std::string::npos);
    CHECK(message.find("any tile after tile " + std::to_string(n - 1) + " is lost") != std::string::npos);
    CHECK(same_points(sspc::io::read_all(*sspc::io::open_point_reader(o.output)), full));

    // Without skip-corrupt nothing is salvaged, and verify fails naming what it recovered.
    DecompressOptions strict;
    const sspc::ErrorCode refused = sspc::test::code_of([&] { f.decode(bad, strict); });
    CHECK((refused == sspc::ErrorCode::Corrupted || refused == sspc::ErrorCode::ChecksumMismatch));
    const auto check = sspc::streaming::check_container(bad);
    CHECK_FALSE(check.passed());
    REQUIRE(check.salvage);
    CHECK(check.salvage->tiles == f.frames.size());
    CHECK(check.tiles == f.frames.size());
    CHECK(check.bad_tiles.empty());
  }
}

TEST_CASE("salvage: tiles asked for past the recovered ones are reported lost", "[streaming][salvage]") {
  const SalvageFixture f("salvage-query", false);
  REQUIRE(f.frames.size() >= kTiles);
  const std::string cut = f.save(f.cut(f.frames[3].offset + 5), "cut.sspc");
  DecompressOptions o;
  o.skip_corrupt = true;
  o.fail_after_salvage = false;
  o.tiles = std::vector<std::size_t>{1, 5};
  o.input = cut;
  o.output = f.dir.file("query.ply");
  const auto report = sspc::streaming::decompress_file(o);
  REQUIRE(report.skipped.size() == 1);
  CHECK(report.skipped[0].tile == 5);
  CHECK(report.tiles == 1);
  CHECK(same_points(sspc::io::read_all(*sspc::io::open_point_reader(o.output)), f.tile_points[1]));
}

TEST_CASE("salvage: kept points without attributes (their heads measured) cut anywhere", "[streaming][salvage][kept]") {
  const SalvageFixture f("salvage-kept", false, Coding::KeptPoints);
  REQUIRE(f.bytes[8] == 5);
  check_cuts_between_and_after_frames(f);
  check_cuts_inside_frames(f);
}

namespace {

// Where to change a byte of frame t so that the scan sees it: its magic, or
// the first byte from the middle of its payload on whose change the frame
// no longer decodes. Without the index's checksum the scan judges a frame
// by decoding it, and a changed byte of a range-coded stream can still
// decode (to other values), which the scan cannot tell from intact.
std::uint64_t damage_offset(const SalvageFixture& f, std::size_t t, bool magic) {
  const TileIndexEntry& e = f.frames[t];
  if (magic) return e.offset + 1;
  for (std::uint64_t at = e.offset + e.size / 2; at < e.offset + e.size; ++at) {
    std::vector<std::uint8_t> b = f.cut(f.frames_end());
    b[at] ^= 0x5a;
    auto reader = sspc::io::ContainerReader::from_source_tolerating_index(
        sspc::io::memory_source(std::move(b), "probe.sspc"));
    const auto report = sspc::streaming::salvage_tiles(reader, sspc::streaming::decoding_context(reader));
    if (!report.lost.empty() || report.tiles < kTiles) return at;
  }
  FAIL("no byte in the second half of frame " << t << " is seen when changed");
  return 0;
}

// The fixture with its index and footer cut off and one byte of each frame
// in `damaged` changed (its payload's middle, or its magic): the scan goes
// on past each damaged frame and gives back every other tile.
void check_damage_before_the_cut(const SalvageFixture& f, const std::vector<std::size_t>& damaged, bool magic) {
  REQUIRE(f.frames.size() == kTiles);
  std::vector<std::uint8_t> b = f.cut(f.frames_end());
  for (const std::size_t t : damaged) b[damage_offset(f, t, magic)] ^= 0x5a;
  INFO("frames " << damaged.front() << " to " << damaged.back() << " damaged " << (magic ? "in their magic" : "inside"));
  sspc::streaming::SalvageReport report;
  const std::vector<TileIndexEntry> tiles = scanned_with_lost(f, b, report);
  REQUIRE(tiles.size() == kTiles);
  CHECK(report.tiles == kTiles - damaged.size());
  for (std::size_t t = 0; t < kTiles; ++t) {
    if (std::find(damaged.begin(), damaged.end(), t) != damaged.end()) continue;
    TileIndexEntry want = f.frames[t];
    want.point_count = 0;
    CHECK(tiles[t] == want);
  }
  // Consecutive damaged frames are one lost run; the last frame is whole.
  REQUIRE_FALSE(report.lost.empty());
  CHECK(report.lost.front().first == damaged.front());
  CHECK(report.lost.back().last == damaged.back());
  CHECK(report.lost.front().offset == f.frames[damaged.front()].offset);
  CHECK(report.frames_end == f.frames_end());

  // Decoded, the output is every other tile's points, in tile order, and
  // the lost ones are reported skipped.
  DecompressOptions o;
  o.skip_corrupt = true;
  o.fail_after_salvage = false;
  o.input = f.save(b, "damaged.sspc");
  o.output = f.dir.file("salvaged.ply");
  std::filesystem::remove(o.output);
  const auto decoded = sspc::streaming::decompress_file(o);
  PointBlock want;
  want.set_attribute_fields(f.fields);
  for (std::size_t t = 0; t < kTiles; ++t)
    if (std::find(damaged.begin(), damaged.end(), t) == damaged.end()) want.append_all(f.tile_points[t]);
  CHECK(same_points(sspc::io::read_all(*sspc::io::open_point_reader(o.output)), want));
  REQUIRE(decoded.skipped.size() == damaged.size());
  CHECK(decoded.skipped.front().reason.find("lost") != std::string::npos);
  const std::string summary = sspc::streaming::salvage_summary("damaged.sspc", *decoded.salvage);
  CHECK(summary.find(" lost, bytes " + std::to_string(f.frames[damaged.front()].offset)) != std::string::npos);

  // verify names the lost tiles as bad ones.
  const auto check = sspc::streaming::check_container(o.input);
  CHECK_FALSE(check.passed());
  CHECK(check.tiles == kTiles);
  CHECK(check.bad_tiles.size() == damaged.size());
}

}  // namespace

TEST_CASE("salvage: the scan goes on past a damaged frame to the tiles after it", "[streaming][salvage]") {
  for (const bool attributes : {false, true}) {
    const SalvageFixture f(attributes ? "salvage-resync-v6" : "salvage-resync-v5", attributes);
    for (const bool magic : {false, true}) {
      check_damage_before_the_cut(f, {2}, magic);
      check_damage_before_the_cut(f, {0}, magic);
      check_damage_before_the_cut(f, {3, 4}, magic);
    }
  }
}

// Found by fuzz_salvage: a frame past damage whose own number is damaged
// (here 1000, a few hundred bytes on) was taken, and every number below it
// became a lost tile; from a 7 KB file, millions of them.
TEST_CASE("salvage: a frame numbered past what the bytes before it could hold is damage", "[streaming][salvage]") {
  const SalvageFixture f("salvage-numbered", false);
  REQUIRE(f.frames.size() == kTiles);
  std::vector<std::uint8_t> b = f.cut(f.frames_end());
  b[damage_offset(f, 1, true)] ^= 0x5a;  // frame 1's magic: the scan resyncs
  const std::uint64_t number_at = f.frames[2].offset + 4;
  REQUIRE(f.frames[2].offset - f.frames[1].offset < 1000 * sspc::io::kTileFrameHeaderSize);
  const std::uint32_t wrong = 1000;
  for (int k = 0; k < 4; ++k) b[number_at + k] = static_cast<std::uint8_t>(wrong >> (8 * k));
  sspc::streaming::SalvageReport report;
  const std::vector<TileIndexEntry> tiles = scanned_with_lost(f, b, report);
  CHECK(tiles.size() == kTiles);
  CHECK(report.tiles == kTiles - 2);
  REQUIRE(report.lost.size() == 1);
  CHECK(report.lost.front().first == 1);
  CHECK(report.lost.front().last == 2);
}

TEST_CASE("salvage: the fuzz seeds, damaged files all, each give back tiles and account for every one",
          "[streaming][salvage][corpus]") {
  const std::filesystem::path dir = std::filesystem::path(SSPC_FUZZ_CORPUS) / "fuzz_salvage";
  REQUIRE(std::filesystem::is_directory(dir));
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    CAPTURE(entry.path().filename().string());
    auto reader = sspc::io::ContainerReader::from_source_tolerating_index(
        sspc::io::open_file_source(entry.path().string()));
    REQUIRE_FALSE(reader.index_problem().empty());
    const auto report = sspc::streaming::salvage_tiles(reader, sspc::streaming::decoding_context(reader));
    std::size_t lost = 0;
    for (const auto& run : report.lost) lost += run.last - run.first + 1;
    CHECK(report.tiles > 0);
    CHECK(report.tiles + lost == reader.tile_count());
    for (std::size_t t = 0; t < reader.tile_count(); ++t)
      if (reader.lost_reason(t).empty()) CHECK_NOTHROW(reader.read_tile_payload(t));
    ++files;
  }
  CHECK(files >= 4);
}
