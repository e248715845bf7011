// `sspc synth --kind city` end to end: the PLY holds the generator's points
// as floats, in the order the generator gives them.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/tools/synth_test_support.hpp"
#include "tools/command.hpp"
#include "tools/synth/city_scan.hpp"

namespace {

namespace fs = std::filesystem;

int run_synth(const std::string& arguments) {
  CLI::App app{"test"};
  app.require_subcommand(1);
  sspc::tools::CommandRunner run = sspc::tools::add_synth_command(app);
  app.parse("synth " + arguments, false);
  return run();
}

// The float body of a binary PLY with one vertex element of x, y, z.
std::vector<float> read_binary_xyz(const std::string& path, std::uint64_t vertices) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  const std::string end = "end_header\n";
  const std::size_t body = bytes.find(end);
  REQUIRE(body != std::string::npos);
  const std::string header = bytes.substr(0, body);
  CHECK(header.find("format binary_little_endian 1.0") != std::string::npos);
  CHECK(header.find("element vertex " + std::to_string(vertices) + "\n") != std::string::npos);
  REQUIRE(bytes.size() - body - end.size() == vertices * 12);
  std::vector<float> xyz(vertices * 3);
  std::memcpy(xyz.data(), bytes.data() + body + end.size(), vertices * 12);
  return xyz;
}

}  // namespace

TEST_CASE("synth --kind city writes the city generator's points", "[synth][city][cli]") {
  const fs::path dir = fs::temp_directory_path() / ("sspc-city-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = (dir / "city.ply").string();
  REQUIRE(run_synth("-o " + out + " --points 12345 --kind city --seed 9") == 0);
  sspc::tools::CityScanOptions options;
  options.points = 12345;
  options.seed = 9;
  sspc::tools::CityScanGenerator generator(options);
  CHECK(read_binary_xyz(out, 12345) == sspc::tools::test::drain_as_float(generator, 4096));
  fs::remove_all(dir);
}
