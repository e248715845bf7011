#include "sspc/process.hpp"

#include <cstdint>
#include <cstdlib>
#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#endif

namespace sspc {

// Why these settings, measured on the command line's runs:
// - one arena: with an arena per worker glibc keeps every arena's
//   high-water mark, and peak memory grew with the number of tiles
//   (164 MiB at 5 M points, 237 MiB at 500 M); with one it stays flat;
// - large blocks from the heap, kept when freed: mapping and unmapping them
//   per tile cost a tenth of the run in page faults; the streaming layer
//   trims the heap every few tiles instead;
// - the first blocks on 2 MiB pages: on 4 KiB pages the bunny's encode took
//   19,000 page faults, more than a quarter of its time; with the stretch
//   below, 600. Over 256 MiB a 50 M point city run, whose tiles free and
//   reuse the stretch, peaked 47 MiB higher (freed pieces of huge pages stay
//   resident); over 128 MiB it peaks as without the advice.
void tune_process_allocator() {
#if defined(__GLIBC__)
  constexpr int kLargeBlock = 512 << 20;
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_THRESHOLD, kLargeBlock);
  mallopt(M_TRIM_THRESHOLD, kLargeBlock);
#if defined(MADV_HUGEPAGE)
  // Grown once by a stretch advised for huge pages and given back, the heap
  // serves its first blocks from 2 MiB pages; nothing is resident until
  // touched, and a kernel without such pages ignores the advice.
  constexpr std::size_t kStretch = std::size_t{128} << 20;
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  void* block = std::malloc(kStretch);
  if (!block) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t last = (begin + kStretch) & ~(kHugePage - 1);
  madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  std::free(block);
#endif
#endif
}

}  // namespace sspc
