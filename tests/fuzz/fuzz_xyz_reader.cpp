// Arbitrary bytes as XYZ text, through format detection as the command
// line sees them (so the same target reaches the PCD and text paths of
// detection): every point read, or sspc::Error.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "error/error.hpp"
#include "io/point_format.hpp"
#include "io/xyz_reader.hpp"
#include "point_reader_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    auto reader =
        sspc::io::open_xyz_reader_from_bytes(std::vector<std::uint8_t>(data, data + size), "fuzz");
    sspc::io::fuzz::drain(*reader);
  } catch (const sspc::Error&) {
  }
  try {
    sspc::io::detect_point_format({data, size}, "fuzz");
  } catch (const sspc::Error&) {
  }
  return 0;
}
