#pragma once
// The engine's per-seed stages run over seed ranges in parallel. Ranges are
// fixed chunks of the seed order, independent of the thread count, so that
// anything gathered per chunk comes out in the same order on every run.
#include <algorithm>
#include <cstddef>
#include <functional>

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>
#include <tbb/task_arena.h>

#include "engine/piece_runner.hpp"
#include "error/error.hpp"

namespace sspc::streaming {

constexpr std::size_t kSeedChunk = 64;

// A job that fails (or is cancelled) elsewhere cancels the loops of the
// tiles still in flight, which then return with pieces not run: the tile is
// given up rather than finished from what was not made. The job's first
// exception is the one its caller sees; this one is dropped.
inline void give_up_if_cancelled() {
  if (tbb::is_current_task_group_canceling())
    throw Error(ErrorCode::Internal, "a tile's parallel loop was cancelled: the job is stopping");
}

// The arena a job's parallel stages run in: `threads` workers, 0 for all cores.
inline tbb::task_arena worker_arena(int threads) {
  return tbb::task_arena(threads > 0 ? threads : tbb::task_arena::automatic);
}

// The engine's own pieces on the arena's threads.
inline engine::PieceRunner parallel_pieces() {
  return [](std::size_t pieces, const std::function<void(std::size_t)>& body) {
    tbb::parallel_for(std::size_t{0}, pieces, [&](std::size_t p) { body(p); });
    give_up_if_cancelled();
  };
}

inline std::size_t seed_chunk_count(std::size_t seeds) {
  return (seeds + kSeedChunk - 1) / kSeedChunk;
}

// body(chunk, begin, end) for every chunk of [0, seeds), in parallel.
template <class Body>
void for_seed_chunks(std::size_t seeds, Body&& body) {
  tbb::parallel_for(std::size_t{0}, seed_chunk_count(seeds), [&](std::size_t c) {
    body(c, c * kSeedChunk, std::min(seeds, (c + 1) * kSeedChunk));
  });
  give_up_if_cancelled();
}

// The engine's ranges (engine/codec/tile_coding_stages.hpp) as seed chunks in parallel.
struct SeedChunkRanges {
  std::size_t chunks(std::size_t n) const { return seed_chunk_count(n); }
  template <class Body>
  void operator()(std::size_t n, Body&& body) const {
    for_seed_chunks(n, body);
  }
  engine::PieceRunner pieces() const { return parallel_pieces(); }
};

}  // namespace sspc::streaming
