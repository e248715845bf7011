// The public API of include/sspc, in process: memory round trips against
// the file calls, queries against full decodes, progress, cancellation and
// error codes.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "io/point_format.hpp"
#include "io/point_reader.hpp"
#include "sspc/sspc.hpp"
#include "tests/codec/codec_test_support.hpp"
#include "tools/synth/relief_scan.hpp"

namespace sspc::test {

namespace {

// A relief scan with an intensity that follows its height.
struct SampleCloud {
  std::vector<double> xyz;
  std::vector<std::uint16_t> intensity;

  explicit SampleCloud(std::uint64_t points) {
    tools::ReliefScanGenerator scan({points, 7, -1});
    io::PointBlock block;
    while (scan.next(block, 1 << 14) > 0) xyz.insert(xyz.end(), block.xyz.begin(), block.xyz.end());
    for (std::size_t i = 0; i < xyz.size(); i += 3)
      intensity.push_back(static_cast<std::uint16_t>(1000 + 4000 * std::clamp(xyz[i + 2], -1.0, 1.0)));
  }
  PointsView view() const { return {xyz.data(), xyz.size() / 3, {{"Intensity", ValueType::U16, intensity.data()}}}; }
};

const SampleCloud& sample() {
  static const SampleCloud cloud(30000);
  return cloud;
}

CompressSettings small_tiles() {
  CompressSettings s;
  s.threads = 2;
  s.tile_points = 8000;  // several tiles, so that boxes and tiles choose among them
  return s;
}

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  write_file(path, std::string(bytes.begin(), bytes.end()));
}

std::vector<std::uint16_t> u16_values(const AttributeColumn& c) {
  std::vector<std::uint16_t> v(c.values.size() / 2);
  std::memcpy(v.data(), c.values.data(), c.values.size());
  return v;
}

// The points of `cloud` inside `box`, in order.
PointCloud inside(const PointCloud& cloud, const Box& box) {
  PointCloud kept;
  for (const AttributeColumn& c : cloud.attributes) kept.attributes.push_back({c.name, c.type, {}});
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    bool in = true;
    for (int a = 0; a < 3; ++a) in = in && box.min[a] <= cloud.xyz[3 * i + a] && cloud.xyz[3 * i + a] <= box.max[a];
    if (!in) continue;
    kept.xyz.insert(kept.xyz.end(), &cloud.xyz[3 * i], &cloud.xyz[3 * i] + 3);
    for (std::size_t f = 0; f < cloud.attributes.size(); ++f) {
      const std::size_t w = value_size(cloud.attributes[f].type);
      const auto* v = &cloud.attributes[f].values[w * i];
      kept.attributes[f].values.insert(kept.attributes[f].values.end(), v, v + w);
    }
  }
  return kept;
}

}  // namespace

TEST_CASE("points compressed from memory decode to what decompress_file writes", "[api]") {
  ScratchDir dir("api-round-trip");
  CompressSummary summary;
  const std::vector<std::uint8_t> bytes = compress(sample().view(), small_tiles(), &summary);
  REQUIRE(summary.points_in == sample().xyz.size() / 3);
  REQUIRE(summary.bytes == bytes.size());
  REQUIRE(summary.tiles > 1);
  REQUIRE(summary.attributes == std::vector<std::string>{"intensity"});
  write_bytes(dir.file("a.sspc"), bytes);

  const PointCloud memory = decompress(dir.file("a.sspc"));
  decompress_file(dir.file("a.sspc"), dir.file("a.ply"));
  const io::PointBlock file = io::read_all(*io::open_point_reader(dir.file("a.ply")));
  REQUIRE(memory.size() == file.size());
  REQUIRE(memory.size() > summary.points_in / 2);
  // The file is written in floats: the same points, rounded.
  std::size_t differ = 0;
  for (std::size_t i = 0; i < memory.xyz.size(); ++i)
    differ += static_cast<float>(memory.xyz[i]) != static_cast<float>(file.xyz[i]);
  CHECK(differ == 0);
  REQUIRE(memory.attributes.size() == 1);
  CHECK(memory.attributes[0].name == "intensity");
  CHECK(memory.attributes[0].type == ValueType::U16);
  std::vector<std::uint16_t> from_file;
  for (std::size_t i = 0; i < file.size(); ++i) from_file.push_back(static_cast<std::uint16_t>(file.attributes.get(0, i)));
  CHECK(u16_values(memory.attributes[0]) == from_file);

  // From the bytes themselves, and from a file compressed by compress_file.
  const PointCloud from_bytes = decompress(std::span<const std::uint8_t>(bytes));
  CHECK(from_bytes.xyz == memory.xyz);
  CHECK(u16_values(from_bytes.attributes[0]) == u16_values(memory.attributes[0]));
  compress(sample().view(), dir.file("b.sspc"), small_tiles());
  CHECK(decompress(dir.file("b.sspc")).xyz == memory.xyz);
}

TEST_CASE("a query gives exactly the full decode's points inside its box, reading only its tiles", "[api]") {
  ScratchDir dir("api-query");
  compress(sample().view(), dir.file("a.sspc"), small_tiles());
  const Container container(dir.file("a.sspc"));
  const ContainerInfo& info = container.info();
  REQUIRE(info.tiles == container.tiles().size());
  REQUIRE(info.tiles > 1);
  CHECK(info.input_points == sample().xyz.size() / 3);
  CHECK(info.radius > 0);
  REQUIRE(info.attributes.size() == 1);
  CHECK(info.attributes[0].name == "intensity");
  std::uint64_t owned = 0;
  for (const TileInfo& t : container.tiles()) owned += t.points;
  CHECK(owned == info.input_points);

  const PointCloud all = container.decode();
  const Box& b = info.bbox;
  Box box = b;  // the lower left quarter
  for (int a = 0; a < 2; ++a) box.max[a] = b.min[a] + 0.5 * (b.max[a] - b.min[a]);
  DecodeSummary part;
  DecodeRequest request;
  request.box = box;
  const PointCloud queried = container.decode(request, &part);
  const PointCloud expected = inside(all, box);
  REQUIRE(queried.size() > 0);
  CHECK(queried.xyz == expected.xyz);
  CHECK(queried.attributes[0].values == expected.attributes[0].values);
  CHECK(container.query(box).xyz == expected.xyz);
  CHECK(part.tiles < info.tiles);

  // One tile alone is a part of the whole, as decoded with it.
  const PointCloud first = container.decode_tiles({0});
  REQUIRE(first.size() > 0);
  CHECK(std::equal(first.xyz.begin(), first.xyz.end(), all.xyz.begin()));
  DecodeRequest no_attributes;
  no_attributes.attributes = std::vector<std::string>{};
  CHECK(container.decode_tiles({0}, no_attributes).attributes.empty());
}

TEST_CASE("a request for a spacing reaches every decode, a box query gives its crop, bad ones are refused",
          "[api][spacing]") {
  ScratchDir dir("api-spacing");
  compress(sample().view(), dir.file("a.sspc"), small_tiles());
  const Container container(dir.file("a.sspc"));
  const PointCloud stored = container.decode();
  DecodeRequest coarse;
  coarse.spacing = 3 * std::sqrt((container.info().bbox.max[0] - container.info().bbox.min[0]) *
                                 (container.info().bbox.max[1] - container.info().bbox.min[1]) /
                                 static_cast<double>(stored.size()));
  const PointCloud all = container.decode(coarse);
  REQUIRE(all.size() > 0);
  CHECK(all.size() < stored.size() / 4);
  REQUIRE(all.attributes.size() == 1);
  CHECK(all.attributes[0].values.size() == 2 * all.size());
  CHECK(decompress(dir.file("a.sspc"), coarse).xyz == all.xyz);
  const Box& b = container.info().bbox;
  Box box = b;
  for (int a = 0; a < 2; ++a) box.max[a] = b.min[a] + 0.5 * (b.max[a] - b.min[a]);
  const PointCloud expected = inside(all, box);
  REQUIRE(expected.size() > 0);
  CHECK(container.query(box, coarse).xyz == expected.xyz);
  CHECK(container.query(box, coarse).attributes[0].values == expected.attributes[0].values);

  DecodeRequest both = coarse;
  both.points_per_unit_area = 10.0;
  DecodeRequest zero;
  zero.points_per_unit_area = 0.0;
  for (const DecodeRequest& bad : {both, zero}) {
    try {
      container.decode(bad);
      FAIL("a bad spacing request was decoded");
    } catch (const Error& e) {
      CHECK(e.code() == ErrorCode::InvalidArgument);
    }
  }
}

TEST_CASE("progress reaches every stage, and a callback returning false cancels and leaves nothing", "[api]") {
  ScratchDir dir("api-progress");
  CompressSettings s = small_tiles();
  std::vector<std::string> stages;
  std::uint64_t last_tiles = 0, tiles_total = 0;
  s.progress = [&](const Progress& p) {
    if (stages.empty() || stages.back() != p.stage) stages.push_back(p.stage);
    if (p.stage == "coding") last_tiles = p.tiles_done, tiles_total = p.tiles_total;
    return true;
  };
  const CompressSummary done = compress(sample().view(), dir.file("a.sspc"), s);
  CHECK(stages == std::vector<std::string>{"bucketing", "dictionary", "coding"});
  CHECK(last_tiles == done.tiles);
  CHECK(tiles_total == done.tiles);

  // Stopped before the tiles, and with tiles in flight on every worker
  // (whose own parallel loops the stop cuts short).
  for (std::uint64_t stop_at = 0; stop_at < 4; ++stop_at) {
    s.progress = [stop_at](const Progress& p) { return !(p.stage == "coding" && p.tiles_done >= stop_at); };
    CHECK_THROWS_AS(compress(sample().view(), dir.file("b.sspc"), s), Cancelled);
    // No output, no spool, no buckets.
    CHECK(dir.entries() == std::vector<std::string>{"a.sspc"});
  }

  DecodeRequest r;
  int calls = 0;
  r.progress = [&](const Progress&) { return ++calls < 2; };
  CHECK_THROWS_AS(decompress_file(dir.file("a.sspc"), dir.file("a.ply"), r), Cancelled);
  CHECK(calls == 2);
  CHECK(dir.entries() == std::vector<std::string>{"a.sspc"});
}

TEST_CASE("errors come as sspc::Error with the cause's code", "[api]") {
  ScratchDir dir("api-errors");
  CHECK(code_of([&] { Container c(dir.file("missing.sspc")); }) == ErrorCode::Io);
  write_file(dir.file("junk.sspc"), std::string(4096, 'x'));
  CHECK(code_of([&] { Container c(dir.file("junk.sspc")); }) == ErrorCode::Corrupted);
  const std::vector<std::uint8_t> junk(300, 7);
  CHECK(code_of([&] { decompress(std::span<const std::uint8_t>(junk)); }) == ErrorCode::Corrupted);

  compress(sample().view(), dir.file("a.sspc"), small_tiles());
  const Container c(dir.file("a.sspc"));
  CHECK(code_of([&] { c.decode_tiles({c.tiles().size()}); }) == ErrorCode::InvalidArgument);
  DecodeRequest missing;
  missing.attributes = std::vector<std::string>{"red"};
  CHECK(code_of([&] { c.decode(missing); }) == ErrorCode::InvalidArgument);
  PointsView bad = sample().view();
  bad.attributes.push_back(bad.attributes[0]);  // the same name twice
  CHECK(code_of([&] { compress(bad); }) == ErrorCode::InvalidArgument);
}

}  // namespace sspc::test
