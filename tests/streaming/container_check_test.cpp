// sspc verify's engine and decompress --skip-corrupt on damaged files: every
// bad tile is named, the good ones still decode, and an index that disagrees
// with its tiles is caught.
#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "io/checksum.hpp"
#include "io/container_reader.hpp"
#include "streaming/compressor.hpp"
#include "streaming/container_check.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::streaming::check_container;
using sspc::streaming::DecompressOptions;

struct DamageFixture {
  sspc::test::ScratchDir dir{"damage"};
  std::string file = dir.file("tiled.sspc");
  std::vector<std::uint8_t> bytes;
  std::size_t tiles = 0;

  DamageFixture() {
    sspc::test::write_ply(dir.file("in.ply"), sspc::test::make_relief(160, 0.1, 77).noisy);
    sspc::streaming::CompressOptions o;
    o.inputs = {dir.file("in.ply")};
    o.output = file;
    o.tile_points = 5000;
    o.codec.error = 0.1;
    tiles = sspc::streaming::compress_file(o).tiles;
    bytes = sspc::test::file_bytes(file);
  }

  const sspc::io::TileIndexEntry entry(std::size_t t) const {
    return sspc::io::ContainerReader::from_bytes(bytes, "x").tile(t);
  }
  void save(const std::vector<std::uint8_t>& b, const std::string& name) const {
    std::ofstream(dir.file(name), std::ios::binary).write(reinterpret_cast<const char*>(b.data()),
                                                          static_cast<std::streamsize>(b.size()));
  }
};

std::uint64_t decoded_points(const std::string& in, const std::string& out, DecompressOptions o = {}) {
  o.input = in;
  o.output = out;
  return sspc::streaming::decompress_file(o).points_out;
}

}  // namespace

TEST_CASE("check_container passes a good file and names every bad tile", "[streaming][verify]") {
  const DamageFixture f;
  REQUIRE(f.tiles >= 4);
  CHECK(check_container(f.file).passed());

  std::vector<std::uint8_t> damaged = f.bytes;
  for (std::size_t t : {std::size_t{1}, f.tiles - 1}) {
    const auto e = f.entry(t);
    damaged[e.offset + e.size / 2] ^= 0x40;
  }
  f.save(damaged, "damaged.sspc");
  const auto check = check_container(f.dir.file("damaged.sspc"));
  REQUIRE(check.file_problem.empty());
  REQUIRE(check.bad_tiles.size() == 2);
  CHECK(check.bad_tiles[0].tile == 1);
  CHECK(check.bad_tiles[1].tile == f.tiles - 1);
  CHECK(check.bad_tiles[0].reason.find("tile 1") != std::string::npos);
}

TEST_CASE("skip-corrupt decodes every undamaged tile", "[streaming][verify]") {
  const DamageFixture f;
  std::vector<std::uint8_t> damaged = f.bytes;
  const auto e = f.entry(2);
  damaged[e.offset + e.size - 3] ^= 0x01;
  f.save(damaged, "damaged.sspc");
  const std::string bad = f.dir.file("damaged.sspc");

  CHECK(sspc::test::code_of([&] { decoded_points(bad, f.dir.file("a.ply")); }) ==
        sspc::ErrorCode::ChecksumMismatch);
  DecompressOptions skip;
  skip.skip_corrupt = true;
  skip.output = f.dir.file("b.ply");
  skip.input = bad;
  const auto report = sspc::streaming::decompress_file(skip);
  REQUIRE(report.skipped.size() == 1);
  CHECK(report.skipped[0].tile == 2);
  std::uint64_t others = 0;
  for (std::size_t t = 0; t < f.tiles; ++t) {
    if (t == 2) continue;
    DecompressOptions one;
    one.tiles = std::vector<std::size_t>{t};
    others += decoded_points(f.file, f.dir.file("t" + std::to_string(t) + ".ply"), one);
  }
  CHECK(report.points_out == others);
}

TEST_CASE("a tile whose region disagrees with the index is corrupt", "[streaming][verify]") {
  const DamageFixture f;
  std::vector<std::uint8_t> b = f.bytes;
  // Move tile 0's region in the index, then re-seal the index checksum so
  // only the disagreement with the tile header is left to find.
  std::uint64_t index_offset = 0;
  std::memcpy(&index_offset, &b[b.size() - 32], 8);
  double x = 0;
  std::memcpy(&x, &b[index_offset], 8);
  x -= 1.0;
  std::memcpy(&b[index_offset], &x, 8);
  const std::uint64_t sum = sspc::io::xxh64({b.data() + index_offset, 88 * f.tiles});
  std::memcpy(&b[b.size() - 16], &sum, 8);
  f.save(b, "moved.sspc");
  const auto check = check_container(f.dir.file("moved.sspc"));
  REQUIRE(check.bad_tiles.size() == 1);
  CHECK(check.bad_tiles[0].tile == 0);
  CHECK(check.bad_tiles[0].reason.find("differs from the index") != std::string::npos);
}

TEST_CASE("a damaged header is reported as a file problem", "[streaming][verify]") {
  const DamageFixture f;
  std::vector<std::uint8_t> b = f.bytes;
  b[20] ^= 0xFF;  // inside the origin: the header checksum fails
  f.save(b, "header.sspc");
  const auto check = check_container(f.dir.file("header.sspc"));
  CHECK_FALSE(check.passed());
  CHECK(check.file_problem.find("checksum") != std::string::npos);
}
