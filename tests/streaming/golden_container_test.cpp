// Containers written by earlier builds, committed with their decoded
// clouds: they must keep opening, verifying and decoding to the same bytes,
// so a change that breaks files already in users' archives is seen. Each
// was made by the build of its format version N, and never changes
// (docs/format.md):
//   sspc synth --points 6000 -o g.ply
//   sspc compress g.ply -o relief-vN.sspc --tile-points 2000 -T 1
//   sspc decompress relief-vN.sspc -o relief-vN.decoded.ply
// and, for version 5, whose direct points may be a spinning sensor's
// sweeps (5 of its 8 tiles hold them, the others lattice cells):
//   sspc synth --kind lidar --points 12000 -o g.ply
//   sspc compress g.ply -o lidar-v5.sspc --tile-points 2000 --max-error 0.1 -T 1
//   sspc decompress lidar-v5.sspc -o lidar-v5.decoded.ply
// and, for version 5 with a tilted sensor away from the origin (direct
// form 3: its one tile's direct points all swept around the located pose):
//   sspc synth --kind lidar --points 20000 --rings 16 --elevations uneven --mount-height 1.8
//     --pose 512300.5,4181200.25,35.7,0.7,0.02,-0.01 -o g.ply   (one line)
//   sspc compress g.ply -o lidar-posed-v5.sspc --max-error 0.1 -T 1
//   sspc decompress lidar-posed-v5.sspc -o lidar-posed-v5.decoded.ply
// and, for version 6, whose tiles carry attributes (intensity,
// classification, GPS time and colour, tests/data/golden/attributed_ply.py):
//   sspc synth --points 6000 -o g.ply && python3 attributed_ply.py g.ply ga.ply
//   sspc compress ga.ply -o attributes-v6.sspc --tile-points 2000 -T 1
//   sspc decompress attributes-v6.sspc -o attributes-v6.decoded.ply
// and, for kept points (parameters "SPP5"; one tile in sequence, three in
// lattice order, the points with x > 0 being shuffled):
//   python3 attributed_ply.py g.ply gs.ply --shuffle-right && sspc convert gs.ply gs.las
//   sspc compress gs.las -o kept-v6.sspc --keep-points --tile-points 2000 -T 1
//   sspc decompress kept-v6.sspc -o kept-v6.decoded.ply
// and, for direct streams that stand for more input points than they code
// (parameters "SPP5" point mode 2: 4,450 coded, 2,119 more put back):
//   sspc synth --kind lidar --points 12000 -o g.ply
//   sspc compress g.ply -o fill-v5.sspc --tile-points 2000 -T 1
//   sspc decompress fill-v5.sspc -o fill-v5.decoded.ply
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "io/container_reader.hpp"
#include "streaming/container_check.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

const std::string kGoldenDir = SSPC_GOLDEN_DIR;

struct Golden {
  std::string name;
  std::uint32_t version;
  std::uint64_t direct_points;
  std::size_t tiles = 4;
  std::uint64_t points = 6000;
};

void require_same_decode(const Golden& g) {
  const std::string& name = g.name;
  const std::string golden = kGoldenDir + "/" + name + ".sspc";
  const auto reader = sspc::io::ContainerReader::open_file(golden);
  const std::uint64_t direct_points = g.direct_points;
  CHECK(reader.version() == g.version);
  CHECK(reader.tile_count() == g.tiles);
  CHECK(reader.header().input_point_count == g.points);
  const auto check = sspc::streaming::check_container(golden);
  CHECK(check.passed());
  CHECK(check.direct_points == direct_points);

  sspc::test::ScratchDir dir("golden");
  sspc::streaming::DecompressOptions o;
  o.input = golden;
  o.output = dir.file("decoded.ply");
  for (int threads : {1, 2}) {
    std::filesystem::remove(o.output);
    o.threads = threads;
    sspc::streaming::decompress_file(o);
    INFO(threads << " thread(s)");
    CHECK(sspc::test::same_file_bytes(o.output, kGoldenDir + "/" + name + ".decoded.ply"));
  }
}

}  // namespace

TEST_CASE("the committed version 2 container still decodes to the same points", "[streaming][golden]") {
  require_same_decode({"relief-v2", 2, 0});
}

TEST_CASE("the committed version 3 container still decodes to the same points", "[streaming][golden]") {
  require_same_decode({"relief-v3", 3, 192});
}

TEST_CASE("the committed version 4 container still decodes to the same points", "[streaming][golden]") {
  require_same_decode({"relief-v4", 4, 193});
}

TEST_CASE("the committed version 5 container, sweeps and cells, still decodes to the same points",
          "[streaming][golden]") {
  require_same_decode({"lidar-v5", 5, 11447, 8, 12000});
}

TEST_CASE("the committed container of a tilted sensor's sweeps still decodes to the same points", "[streaming][golden]") {
  require_same_decode({"lidar-posed-v5", 5, 13362, 1, 20000});
}

TEST_CASE("the committed version 6 container, with attributes, still decodes to the same points and values",
          "[streaming][golden]") {
  require_same_decode({"attributes-v6", 6, 193});
}

TEST_CASE("the committed container of kept points still decodes to the same points and values",
          "[streaming][golden][kept]") {
  require_same_decode({"kept-v6", 6, 6000});
}

TEST_CASE("the committed container whose direct points stand for more input points still decodes the same",
          "[streaming][golden]") {
  require_same_decode({"fill-v5", 5, 4450, 8, 12000});
}
