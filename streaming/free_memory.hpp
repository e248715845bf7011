#pragma once
// Gives freed heap pages back to the system every few tiles. Tiles allocate
// and free tens of megabytes each; glibc's allocator keeps such memory in
// its arenas (and raises its mmap threshold after the first large frees),
// so without this the resident size creeps up with the number of tiles
// coded instead of staying at a few tiles' worth. Trimming after every
// tile costs a tenth of the run in page faults; every 16th, about 1 %.
#include <cstddef>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace sspc::streaming {

inline constexpr std::size_t kTilesBetweenTrims = 16;

// Call after tile number `tiles_done` (counting from 1) has been written.
inline void return_free_memory(std::size_t tiles_done) {
#if defined(__GLIBC__)
  if (tiles_done % kTilesBetweenTrims == 0) malloc_trim(0);
#else
  (void)tiles_done;
#endif
}

}  // namespace sspc::streaming
