#pragma once
// How the engine's loops run in parallel without threads of their own: the
// caller hands in a runner, and the engine cuts its work into pieces fixed
// by the data alone, so that results are the same however the pieces run.
#include <cstddef>
#include <functional>

namespace sspc::engine {

// Runs body(piece) for every piece in [0, pieces), in any order and possibly
// at once on several threads. An empty runner means one piece after another.
using PieceRunner = std::function<void(std::size_t pieces, const std::function<void(std::size_t)>& body)>;

inline void run_pieces(const PieceRunner& run, std::size_t pieces, const std::function<void(std::size_t)>& body) {
  if (run && pieces > 1) {
    run(pieces, body);
    return;
  }
  for (std::size_t p = 0; p < pieces; ++p) body(p);
}

// Pieces of `size` items over [0, n): the piece count, and piece p's range.
struct ItemPieces {
  std::size_t n = 0;
  std::size_t size = 1;

  std::size_t count() const { return (n + size - 1) / size; }
  std::size_t begin(std::size_t p) const { return p * size; }
  std::size_t end(std::size_t p) const { return p * size + size < n ? p * size + size : n; }
};

}  // namespace sspc::engine
