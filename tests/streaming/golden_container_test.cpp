// A container written by an earlier build, committed with its decoded
// cloud: it must keep opening, verifying and decoding to the same bytes, so
// a change that breaks files already in users' archives is seen. The files
// were made with
//   sspc synth --points 6000 -o g.ply
//   sspc compress g.ply -o relief-v2.sspc --tile-points 2000 -T 1
//   sspc decompress relief-v2.sspc -o relief-v2.decoded.ply
// and change only with a new format version (docs/format.md).
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "io/container_reader.hpp"
#include "streaming/container_check.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

const std::string kGoldenDir = SSPC_GOLDEN_DIR;

}  // namespace

TEST_CASE("the committed version 2 container still decodes to the same points", "[streaming][golden]") {
  const std::string golden = kGoldenDir + "/relief-v2.sspc";
  const auto reader = sspc::io::ContainerReader::open_file(golden);
  CHECK(reader.tile_count() == 4);
  CHECK(reader.header().input_point_count == 6000);
  CHECK(sspc::streaming::check_container(golden).passed());

  sspc::test::ScratchDir dir("golden");
  sspc::streaming::DecompressOptions o;
  o.input = golden;
  o.output = dir.file("decoded.ply");
  for (int threads : {1, 2}) {
    std::filesystem::remove(o.output);
    o.threads = threads;
    sspc::streaming::decompress_file(o);
    INFO(threads << " thread(s)");
    CHECK(sspc::test::same_file_bytes(o.output, kGoldenDir + "/relief-v2.decoded.ply"));
  }
}
