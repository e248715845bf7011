#pragma once
// Shared by the point reader fuzz targets: reads every point in blocks of
// odd sizes and traps when a reader breaks its contract (a block larger
// than asked, normals of the wrong size, a total other than the count).
#include <cstddef>
#include <cstdint>

#include "io/point_reader.hpp"

namespace sspc::io::fuzz {

inline void drain(PointReader& reader) {
  PointBlock block;
  std::uint64_t total = 0;
  // Odd block sizes cross every internal chunk boundary.
  for (std::size_t max = 1;; max = max % 61 + 7) {
    const std::size_t n = reader.read(block, max);
    if (n == 0) break;
    if (n > max || block.size() != n) __builtin_trap();
    if (block.normals.size() != (reader.has_normals() ? 3 * n : 0)) __builtin_trap();
    total += n;
  }
  if (total != reader.point_count()) __builtin_trap();
}

}  // namespace sspc::io::fuzz
