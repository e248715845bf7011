// A LiDAR frame carried into world coordinates, its sensor tilted, through
// the whole pipeline: the encoder finds the sensor, codes the far rings as
// sweeps around it, and every input point stays within --max-error.
#include <catch2/catch.hpp>

#include <filesystem>
#include <vector>

#include "streaming/compressor.hpp"
#include "streaming/container_check.hpp"
#include "streaming/decompressor.hpp"
#include "tests/codec/codec_test_support.hpp"
#include "tests/tools/synth_test_support.hpp"

namespace {

std::vector<double> posed_frame(const char* pose_text) {
  sspc::tools::SpinningScanOptions o;
  o.points = 120000;
  o.seed = 4;
  o.elevations = sspc::tools::LaserElevations::Uneven;
  o.mount_height = 1.8;
  return sspc::tools::test::posed_frame(o, sspc::tools::WorldPose::parse(pose_text, "test pose"));
}

}  // namespace

TEST_CASE("a posed LiDAR frame is swept around its sensor and keeps the bound", "[streaming][error_bound][sensor]") {
  sspc::test::ScratchDir dir("posed-sensor");
  for (const char* pose : {"512300.5,4181200.25,35.7", "512300.5,4181200.25,35.7,0.7,0.02,-0.01"}) {
    INFO("pose " << pose);
    const std::vector<double> input = posed_frame(pose);
    sspc::test::write_ply(dir.file("in.ply"), input);
    sspc::streaming::CompressOptions o;
    o.inputs = {dir.file("in.ply")};
    o.output = dir.file("out.sspc");
    std::filesystem::remove(o.output);
    o.codec.max_error = 0.05;
    const sspc::streaming::CompressionReport report = sspc::streaming::compress_file(o);
    // The encoder keeps the sweeps only where they code smaller than cells,
    // so how many points go as sweeps follows which points the patches
    // leave direct; a located sensor still carries a good share of them.
    CHECK(report.swept_points > report.direct_points / 8);
    CHECK(sspc::streaming::check_container(o.output).passed());
    sspc::streaming::DecompressOptions d;
    d.input = o.output;
    d.output = dir.file("decoded.ply");
    std::filesystem::remove(d.output);
    sspc::streaming::decompress_file(d);
    CHECK(sspc::test::farthest_from(input, sspc::test::read_ply_points(d.output)) <= 0.05);
  }
}
