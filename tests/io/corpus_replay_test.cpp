// Replays the fuzzing seed corpora: files named valid-* must read in full,
// files named invalid-* must fail with sspc::Error (never anything else).
#include <filesystem>

#include "io/container_reader.hpp"
#include "io/las_reader.hpp"
#include "io/pcd_reader.hpp"
#include "io/ply_reader.hpp"
#include "io/source_metadata.hpp"
#include "io/xyz_reader.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

void drain(PointReader& reader) {
  PointBlock block;
  while (reader.read(block, 3) > 0) {
  }
}

void read_ply(const std::vector<std::uint8_t>& bytes) {
  drain(*open_ply_reader_from_bytes(bytes, "corpus"));
}
void read_las(const std::vector<std::uint8_t>& bytes) {
  drain(*open_las_reader_from_bytes(bytes, "corpus"));
}
void read_pcd(const std::vector<std::uint8_t>& bytes) {
  drain(*open_pcd_reader_from_bytes(bytes, "corpus"));
}
void read_xyz(const std::vector<std::uint8_t>& bytes) {
  drain(*open_xyz_reader_from_bytes(bytes, "corpus"));
}
void read_metadata(const std::vector<std::uint8_t>& bytes) {
  // The fuzz target's oracle too: what parses serializes back to itself.
  if (serialize_source_metadata(parse_source_metadata(bytes, "corpus")) != bytes) {
    throw Error(ErrorCode::Internal, "corpus: metadata does not serialize back");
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

TEST_CASE("las fuzz corpus replays", "[io][las][corpus]") { replay("fuzz_las_reader", read_las); }
TEST_CASE("pcd fuzz corpus replays", "[io][pcd][corpus]") { replay("fuzz_pcd_reader", read_pcd); }
TEST_CASE("xyz fuzz corpus replays", "[io][xyz][corpus]") { replay("fuzz_xyz_reader", read_xyz); }
TEST_CASE("source metadata fuzz corpus replays", "[io][metadata][corpus]") {
  replay("fuzz_source_metadata", read_metadata);
}

TEST_CASE("container fuzz corpus replays", "[io][container][corpus]") {
  replay("fuzz_container_reader", read_container);
}

}  // namespace sspc::io
