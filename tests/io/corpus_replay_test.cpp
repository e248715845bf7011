// Replays the fuzzing seed corpora: files named valid-* must read in full,
// files named invalid-* must fail with sspc::Error (never anything else).
#include <filesystem>

#include "io/container_reader.hpp"
#include "io/ply_reader.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

void read_ply(const std::vector<std::uint8_t>& bytes) {
  auto reader = open_ply_reader_from_bytes(bytes, "corpus");
  PointBlock block;
  while (reader->read(block, 3) > 0) {
  }
}

void read_container(const std::vector<std::uint8_t>& bytes) {
  const ContainerReader reader = ContainerReader::from_bytes(bytes, "corpus");
  for (std::size_t i = 0; i < reader.tile_count(); ++i) reader.read_tile_payload(i);
}

template <class Read>
void replay(const std::string& target, Read read) {
  const std::filesystem::path dir = std::filesystem::path(SSPC_FUZZ_CORPUS) / target;
  REQUIRE(std::filesystem::is_directory(dir));
  std::size_t valid = 0, invalid = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    CAPTURE(name);
    const auto bytes = test::read_bytes(entry.path().string());
    if (name.rfind("valid-", 0) == 0) {
      CHECK_NOTHROW(read(bytes));
      ++valid;
    } else if (name.rfind("invalid-", 0) == 0) {
      CHECK_THROWS_AS(read(bytes), Error);
      ++invalid;
    }
  }
  CHECK(valid > 0);
  CHECK(invalid > 0);
}

}  // namespace

TEST_CASE("ply fuzz corpus replays", "[io][ply][corpus]") { replay("fuzz_ply_reader", read_ply); }

TEST_CASE("container fuzz corpus replays", "[io][container][corpus]") {
  replay("fuzz_container_reader", read_container);
}

}  // namespace sspc::io
