// Replays the tile-decoder fuzz corpus in every test run: valid-* payloads
// decode and sample, invalid-* ones fail with sspc::Error, never otherwise.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/tile_decoder_harness.hpp"

namespace {

std::vector<std::uint8_t> file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("the tile decoder corpus replays with the expected outcomes", "[codec][fuzz_corpus]") {
  const std::filesystem::path dir = std::filesystem::path(SSPC_FUZZ_CORPUS) / "tile_decoder";
  REQUIRE(std::filesystem::is_directory(dir));
  std::size_t valid = 0, invalid = 0, lattice_valid = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    CAPTURE(name);
    const auto bytes = file_bytes(entry.path());
    // Read as parameters "SPP7" read the seeds, any payload decodes or is
    // refused, and one written so decodes.
    if (name.rfind("lattice-valid-", 0) == 0) {
      CHECK_NOTHROW(sspc::fuzz::decode_and_sample(bytes, true));
      ++lattice_valid;
    } else {
      try {
        sspc::fuzz::decode_and_sample(bytes, true);
      } catch (const sspc::Error&) {
      }
    }
    if (name.rfind("valid-", 0) == 0) {
      CHECK_NOTHROW(sspc::fuzz::decode_and_sample(bytes));
      ++valid;
    } else if (name.rfind("invalid-", 0) == 0) {
      CHECK_THROWS_AS(sspc::fuzz::decode_and_sample(bytes), sspc::Error);
      ++invalid;
    }
  }
  CHECK(valid > 0);
  CHECK(invalid > 0);
  CHECK(lattice_valid > 0);
}
