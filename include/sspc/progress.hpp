#pragma once
// Progress of a long job, and how to stop it.
#include <cstdint>
#include <functional>
#include <string>

namespace sspc {

struct Progress {
  // "bucketing", "dictionary", "coding" (compression) or "decoding".
  std::string stage;
  std::uint64_t tiles_done = 0;
  std::uint64_t tiles_total = 0;  // 0 while not known
  std::uint64_t points_done = 0;
  std::uint64_t points_total = 0;  // 0 while not known
};

// Called from one thread at a time (not always the caller's): at the start
// of each stage and after each tile is coded or decoded. Returning false
// stops the job: it removes what it wrote and throws sspc::Cancelled. A
// stop takes effect at the next call, so within about one tile's time,
// except during the first pass over a single input file, which reports
// only its start.
using ProgressCallback = std::function<bool(const Progress&)>;

}  // namespace sspc
