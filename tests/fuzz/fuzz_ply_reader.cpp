// Arbitrary bytes as a PLY file: the reader either reads every declared
// point or throws sspc::Error; blocks never exceed what was asked for.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "error/error.hpp"
#include "io/ply_reader.hpp"
#include "point_reader_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    auto reader =
        sspc::io::open_ply_reader_from_bytes(std::vector<std::uint8_t>(data, data + size), "fuzz");
    sspc::io::fuzz::drain(*reader);
  } catch (const sspc::Error&) {
  }
  return 0;
}
