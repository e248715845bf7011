// ContainerWriter -> ContainerReader: header, blobs, index and payloads come
// back exactly, from a file and from memory.
#include <filesystem>
#include <unistd.h>

#include "container_test_support.hpp"
#include "io/container_reader.hpp"

namespace sspc::io {
namespace {

using namespace test;

std::vector<std::uint8_t> random_bytes(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::uint8_t> out(n);
  for (auto& b : out) b = static_cast<std::uint8_t>(rng.next());
  return out;
}

void require_contents(const ContainerReader& r, const std::vector<std::uint8_t>& params,
                      const std::vector<std::uint8_t>& dict,
                      const std::vector<TileSpec>& tiles) {
  CHECK(r.header() == sample_header());
  CHECK(std::vector<std::uint8_t>(r.parameters().begin(), r.parameters().end()) == params);
  CHECK(std::vector<std::uint8_t>(r.dictionary().begin(), r.dictionary().end()) == dict);
  REQUIRE(r.tile_count() == tiles.size());
  std::uint64_t offset = kFileHeaderSize + params.size() + dict.size();
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    CAPTURE(i);
    const TileIndexEntry& e = r.tile(i);
    CHECK(e.bbox_min == tiles[i].bbox_min);
    CHECK(e.bbox_max == tiles[i].bbox_max);
    CHECK(e.point_count == tiles[i].point_count);
    CHECK(e.seed_count == tiles[i].seed_count);
    CHECK(e.offset == offset);
    CHECK(e.size == kTileFrameHeaderSize + tiles[i].payload.size());
    CHECK(r.read_tile_payload(i) == tiles[i].payload);
    offset += e.size;
  }
  CHECK(r.file_size() ==
        offset + tiles.size() * kTileIndexEntrySize + kFooterSize);
}

}  // namespace

TEST_CASE("container round trip through a file", "[io][container]") {
  TempDir dir("container-round-trip");
  const auto params = random_bytes(300, 1);
  const auto dict = random_bytes(5000, 2);
  std::vector<TileSpec> tiles = sample_tiles();
  tiles.push_back({random_bytes(100000, 3), {-5, -5, -5}, {5, 5, 5}, 1ull << 32, 7});
  const std::string path = dir.file("cloud.sspc");
  std::uint64_t written = 0;
  {
    ContainerWriter writer(path, sample_header(), params, dict);
    for (std::size_t i = 0; i < tiles.size(); ++i) {
      const TileSpec& t = tiles[i];
      CHECK(writer.append_tile(t.payload, t.bbox_min, t.bbox_max, t.point_count,
                               t.seed_count) == i);
    }
    CHECK(writer.tile_count() == tiles.size());
    CHECK_FALSE(std::filesystem::exists(path));
    writer.commit();
    written = writer.bytes_written();
  }
  CHECK(std::filesystem::file_size(path) == written);
  require_contents(ContainerReader::open_file(path), params, dict, tiles);
  require_contents(ContainerReader::from_bytes(read_bytes(path), "copy"), params, dict, tiles);
}

TEST_CASE("container with empty blobs and no tiles", "[io][container]") {
  TempDir dir("container-empty");
  const auto bytes = build_container(dir, sample_header(), {}, {}, {});
  CHECK(bytes.size() == kFileHeaderSize + kFooterSize);
  const ContainerReader r = ContainerReader::from_bytes(bytes);
  require_contents(r, {}, {}, {});
  require_error([&] { r.tile(0); }, ErrorCode::InvalidArgument, "tile 0 requested");
  require_error([&] { r.read_tile_payload(0); }, ErrorCode::InvalidArgument);
}

TEST_CASE("the metadata blob travels between the dictionary and the frames", "[io][container]") {
  TempDir dir("container-metadata");
  const std::vector<std::uint8_t> metadata{7, 8, 9, 10};
  const auto bytes = build_container(dir, sample_header(), {1, 2, 3}, {0xD0, 0xD1}, sample_tiles(), metadata);
  const ContainerReader r = ContainerReader::from_bytes(bytes, "m.sspc");
  CHECK(std::vector<std::uint8_t>(r.metadata().begin(), r.metadata().end()) == metadata);
  CHECK(r.tile(0).offset == kFileHeaderSize + 3 + 2 + metadata.size());
  CHECK(r.read_tile_payload(0) == sample_tiles()[0].payload);
}

TEST_CASE("container writer refuses what the reader would reject", "[io][container]") {
  TempDir dir("container-writer-errors");
  const std::string path = dir.file("x.sspc");
  ContainerHeader bad_scale = sample_header();
  bad_scale.scale = 0;
  require_error([&] { ContainerWriter(path, bad_scale, {}, {}); }, ErrorCode::InvalidArgument,
                "scale");
  ContainerHeader inverted = sample_header();
  inverted.bbox_min[1] = 9;
  require_error([&] { ContainerWriter(path, inverted, {}, {}); }, ErrorCode::InvalidArgument,
                "inverted in y");
  const std::vector<std::uint8_t> big(kMaxParametersSize + 1);
  require_error([&] { ContainerWriter(path, sample_header(), big, {}); },
                ErrorCode::LimitExceeded, "over the limit");
  {
    ContainerWriter writer(path, sample_header(), {}, {});
    require_error([&] { writer.append_tile({}, {0, 0, 0}, {1, 1, 1}, (1ull << 32) + 1, 0); },
                  ErrorCode::LimitExceeded, "tile 0: 4294967297 points");
    const double nan = std::nan("");
    require_error([&] { writer.append_tile({}, {0, nan, 0}, {1, 1, 1}, 1, 0); },
                  ErrorCode::InvalidArgument, "not finite");
    CHECK(writer.tile_count() == 0);
  }
  CHECK(dir.entries().empty());
  require_error([&] { ContainerWriter(dir.file("none/x.sspc"), sample_header(), {}, {}); },
                ErrorCode::Io, "none/x.sspc");
}

TEST_CASE("an uncommitted container leaves no file", "[io][container]") {
  TempDir dir("container-atomic");
  const std::string path = dir.file("y.sspc");
  {
    const std::vector<std::uint8_t> params{1, 2}, dict{3}, payload{9, 9};
    ContainerWriter writer(path, sample_header(), params, dict);
    writer.append_tile(payload, {0, 0, 0}, {0, 0, 0}, 1, 1);
    CHECK_FALSE(std::filesystem::exists(path));
    // An unnamed file where the file system has them, else the named one.
    const std::vector<std::string> during = dir.entries();
    CHECK((during.empty() || during == std::vector<std::string>{"y.sspc.partial-" + std::to_string(::getpid())}));
  }
  CHECK(dir.entries().empty());
}

TEST_CASE("a missing container is an Io error", "[io][container]") {
  require_error([] { ContainerReader::open_file("/nonexistent/c.sspc"); }, ErrorCode::Io,
                "/nonexistent/c.sspc");
}

}  // namespace sspc::io
