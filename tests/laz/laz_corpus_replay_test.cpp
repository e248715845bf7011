// The LAZ fuzz target's committed corpus, replayed in the normal build:
// every input decodes or fails with sspc::Error, as under the fuzzer.
#include <catch2/catch.hpp>

#include <filesystem>

#include "../fuzz/laz_reader_harness.hpp"
#include "laz_test_support.hpp"

namespace sspc::io::laz {

TEST_CASE("laz fuzz corpus replays", "[laz][corpus]") {
  const std::filesystem::path dir = std::filesystem::path(SSPC_FUZZ_CORPUS) / "fuzz_laz_reader";
  REQUIRE(std::filesystem::is_directory(dir));
  std::size_t inputs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    CAPTURE(entry.path().string());
    const auto bytes = test::read_file_bytes(entry.path().string());
    CHECK_NOTHROW(fuzz::feed_laz_reader(bytes.data(), bytes.size()));
    ++inputs;
  }
  CHECK(inputs > 0);
}

}  // namespace sspc::io::laz
