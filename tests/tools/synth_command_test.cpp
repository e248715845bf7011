// `sspc synth` end to end: parse a command line, run it, read the PLY back
// with a parser of the test's own and compare with the generator.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "io/ply_reader.hpp"
#include "io/point_reader.hpp"
#include "tests/tools/synth_test_support.hpp"
#include "tools/command.hpp"
#include "tools/synth/relief_scan.hpp"
#include "tools/synth/spinning_scan.hpp"
#include "tools/synth/world_pose.hpp"

namespace {

namespace fs = std::filesystem;
using sspc::ErrorCode;
using sspc::tools::test::require_error;

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("sspc-synth-test-" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path_), {}));
  }

 private:
  fs::path path_;
};

// Parses `arguments` as `sspc synth ...` would be, then runs the command.
int run_synth(const std::string& arguments) {
  CLI::App app{"test"};
  app.require_subcommand(1);
  sspc::tools::CommandRunner run = sspc::tools::add_synth_command(app);
  app.parse("synth " + arguments, false);
  return run();
}

struct PlyFile {
  std::string format;
  std::uint64_t vertices = 0;
  std::vector<std::string> properties;
  std::vector<float> xyz;
};

// Just enough PLY for what synth writes: one vertex element of three floats.
PlyFile read_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  PlyFile ply;
  std::string line;
  std::getline(in, line);
  REQUIRE(line == "ply");
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      words >> ply.format;
    } else if (key == "element") {
      std::string name;
      words >> name >> ply.vertices;
      REQUIRE(name == "vertex");
    } else if (key == "property") {
      std::string type, name;
      words >> type >> name;
      REQUIRE(type == "float");
      ply.properties.push_back(name);
    }
  }
  REQUIRE(line == "end_header");
  if (ply.format == "binary_little_endian") {
    const std::string body{std::istreambuf_iterator<char>(in), {}};
    REQUIRE(body.size() == ply.vertices * 12);
    ply.xyz.resize(ply.vertices * 3);
    // The host is little-endian, as every machine this project targets.
    std::memcpy(ply.xyz.data(), body.data(), body.size());
  } else {
    float v;
    while (in >> v) ply.xyz.push_back(v);
    REQUIRE(in.eof());
  }
  return ply;
}

std::vector<float> expected_floats(std::uint64_t points, std::uint64_t seed, double noise) {
  sspc::tools::ReliefScanOptions options;
  options.points = points;
  options.seed = seed;
  options.noise = noise;
  sspc::tools::ReliefScanGenerator generator(options);
  return sspc::tools::test::drain_as_float(generator, 1000);
}

}  // namespace

TEST_CASE("synth writes the generator's points as binary float PLY", "[synth][cli]") {
  TempDir dir;
  const std::string out = dir.file("relief.ply");
  REQUIRE(run_synth("-o " + out + " --points 70K --seed 4") == 0);
  const PlyFile ply = read_ply(out);
  CHECK(ply.format == "binary_little_endian");
  CHECK(ply.vertices == 70000);
  CHECK(ply.properties == std::vector<std::string>{"x", "y", "z"});
  CHECK(ply.xyz == expected_floats(70000, 4, -1));
  CHECK(dir.entries() == 1);  // no temporary left behind
}

TEST_CASE("synth --ascii --noise writes the same points as text", "[synth][cli]") {
  TempDir dir;
  const std::string out = dir.file("relief.ply");
  REQUIRE(run_synth("-o " + out + " --points 1.5K --noise 0.0001 --ascii") == 0);
  const PlyFile ply = read_ply(out);
  CHECK(ply.format == "ascii");
  CHECK(ply.vertices == 1500);
  CHECK(ply.xyz == expected_floats(1500, 1, 0.0001));
}

TEST_CASE("synth --kind lidar writes the spinning scan's frame", "[synth][lidar][cli]") {
  TempDir dir;
  const std::string out = dir.file("lidar.ply");
  REQUIRE(run_synth("-o " + out + " --points 20K --kind lidar --seed 5 --noise 0.01") == 0);
  const PlyFile ply = read_ply(out);
  CHECK(ply.vertices == 20000);
  sspc::tools::SpinningScanOptions options;
  options.points = 20000;
  options.seed = 5;
  options.noise = 0.01;
  sspc::tools::SpinningScanGenerator generator(options);
  CHECK(ply.xyz == sspc::tools::test::drain_as_float(generator, 4096));
}

TEST_CASE("synth refuses to overwrite unless forced", "[synth][cli]") {
  TempDir dir;
  const std::string out = dir.file("taken.ply");
  std::ofstream(out) << "keep me";
  require_error([&] { run_synth("-o " + out + " --points 100"); }, ErrorCode::InvalidArgument,
                "-f");
  CHECK(fs::file_size(out) == 7);
  REQUIRE(run_synth("-o " + out + " --points 100 -f") == 0);
  CHECK(read_ply(out).vertices == 100);
}

TEST_CASE("synth rejects unusable arguments before writing anything", "[synth][cli][errors]") {
  TempDir dir;
  const std::string out = dir.file("never.ply");
  require_error([&] { run_synth("-o " + out + " --points 1000 --kind castle"); },
                ErrorCode::InvalidArgument, "kinds: relief, city, lidar");
  require_error([&] { run_synth("-o " + out + " --points 1000 --kind lidar --noise 0.5"); },
                ErrorCode::InvalidArgument, "0.25 m");
  require_error([&] { run_synth("-o " + out + " --points 0"); }, ErrorCode::InvalidArgument, "'0'");
  require_error([&] { run_synth("-o " + out + " --points 20G"); }, ErrorCode::InvalidArgument,
                "outside");
  require_error([&] { run_synth("-o " + out + " --points 12Q"); }, ErrorCode::InvalidArgument,
                "suffix");
  require_error([&] { run_synth("-o " + out + " --points 100 --noise -0.5"); },
                ErrorCode::InvalidArgument, "--noise");
  CHECK(dir.entries() == 0);
  CHECK_THROWS_AS(run_synth("-o " + out), CLI::RequiredError);
  CHECK_THROWS_AS(run_synth("--points 10"), CLI::RequiredError);
}

TEST_CASE("synth reports an unwritable output as an I/O error", "[synth][cli][errors]") {
  TempDir dir;
  require_error([&] { run_synth("-o " + dir.file("missing/dir/out.ply") + " --points 10"); },
                ErrorCode::Io);
}

TEST_CASE("synth --pose writes the posed frame as doubles; lidar options refuse other kinds", "[synth][lidar][cli]") {
  TempDir dir;
  const std::string out = dir.file("posed.ply");
  REQUIRE(run_synth("-o " + out + " --points 5K --kind lidar --rings 32 --elevations uneven --mount-height 1.8 " +
                    "--pose 512300.5,4181200.25,35.7,0.7,0.02,-0.01") == 0);
  auto reader = sspc::io::open_ply_reader(out);
  const std::vector<double> written = sspc::io::read_all(*reader).xyz;
  sspc::tools::SpinningScanOptions options;
  options.points = 5000;
  options.lasers = 32;
  options.elevations = sspc::tools::LaserElevations::Uneven;
  options.mount_height = 1.8;
  sspc::tools::SpinningScanGenerator generator(options);
  sspc::io::PointBlock all;
  all.xyz = sspc::tools::test::drain(generator, 4096);
  sspc::tools::WorldPose({512300.5, 4181200.25, 35.7}, 0.7, 0.02, -0.01).apply(all);
  CHECK(written == all.xyz);  // doubles, bit for bit
  require_error([&] { run_synth("-o " + dir.file("r.ply") + " --points 1000 --rings 32"); }, ErrorCode::InvalidArgument,
                "--kind lidar only");
  CHECK(!fs::exists(dir.file("r.ply")));
}
