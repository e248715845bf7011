#pragma once
// 63-bit Morton (Z-order) codes of 21-bit cell coordinates: bit k of x, y, z
// lands on bits 3k, 3k+1, 3k+2. Seeds are stored in this order, and k-d tree
// queries issued in it touch memory that is already cached.
#include <cstdint>

namespace sspc::engine {

constexpr int kMortonBits = 21;
constexpr std::uint32_t kMortonMaxCell = (1u << kMortonBits) - 1;

// Spreads the low 21 bits of x so that two zero bits follow each one.
constexpr std::uint64_t morton_spread(std::uint32_t x) {
  std::uint64_t v = x & kMortonMaxCell;
  v = (v | v << 32) & 0x001F00000000FFFFull;
  v = (v | v << 16) & 0x001F0000FF0000FFull;
  v = (v | v << 8) & 0x100F00F00F00F00Full;
  v = (v | v << 4) & 0x10C30C30C30C30C3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}

// Inverse of morton_spread on every third bit starting at bit 0.
constexpr std::uint32_t morton_compact(std::uint64_t v) {
  v &= 0x1249249249249249ull;
  v = (v ^ (v >> 2)) & 0x10C30C30C30C30C3ull;
  v = (v ^ (v >> 4)) & 0x100F00F00F00F00Full;
  v = (v ^ (v >> 8)) & 0x001F0000FF0000FFull;
  v = (v ^ (v >> 16)) & 0x001F00000000FFFFull;
  v = (v ^ (v >> 32)) & kMortonMaxCell;
  return static_cast<std::uint32_t>(v);
}

constexpr std::uint64_t morton_encode(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return morton_spread(x) | morton_spread(y) << 1 | morton_spread(z) << 2;
}

}  // namespace sspc::engine
