#pragma once
// One 64-bit hash key for a bucket of seed cells: 21 bits per axis, wrapped,
// so neighbouring buckets of cells near 0 or 2^21 may share a key; callers
// compare the cells themselves, which keeps such collisions harmless.
#include <cstdint>

namespace sspc::engine {

inline std::uint64_t cell_bucket_key(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(x) & 0x1FFFFF) | (static_cast<std::uint64_t>(y) & 0x1FFFFF) << 21 |
         (static_cast<std::uint64_t>(z) & 0x1FFFFF) << 42;
}

}  // namespace sspc::engine
