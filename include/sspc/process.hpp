#pragma once
// Process-wide settings for a program whose main work is sspc jobs.
namespace sspc {

// Sets glibc's allocator as the sspc command line sets it for itself: one
// arena (peak memory stays flat over many tiles, which allocate and free
// tens of megabytes each on whichever worker codes them), blocks up to
// 512 MiB from the heap and kept there when freed (the jobs trim it every
// few tiles), and the heap's first 128 MiB advised for transparent huge
// pages. Without them, glibc maps and unmaps large blocks per request; the
// library keeps its tiles' largest arrays for the next tiles itself, which
// recovers most of the tenth of a compression's time that page faults cost
// (docs/library.md), so this is a choice, not a need. It is permanent and
// affects every allocation of the process, so the library never calls it
// itself: a program or script calls it once, first.
// Does nothing where the C library is not glibc.
void tune_process_allocator();

}  // namespace sspc
