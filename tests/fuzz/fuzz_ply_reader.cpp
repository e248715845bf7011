// Arbitrary bytes as a PLY file: the reader either reads every declared
// point or throws sspc::Error; blocks never exceed what was asked for.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "error/error.hpp"
#include "io/ply_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    auto reader =
        sspc::io::open_ply_reader_from_bytes(std::vector<std::uint8_t>(data, data + size), "fuzz");
    sspc::io::PointBlock block;
    std::uint64_t total = 0;
    // Odd block sizes cross every internal chunk boundary.
    for (std::size_t max = 1;; max = max % 61 + 7) {
      const std::size_t n = reader->read(block, max);
      if (n == 0) break;
      if (n > max || block.size() != n) __builtin_trap();
      if (block.normals.size() != (reader->has_normals() ? 3 * n : 0)) __builtin_trap();
      total += n;
    }
    if (total != reader->point_count()) __builtin_trap();
  } catch (const sspc::Error&) {
  }
  return 0;
}
