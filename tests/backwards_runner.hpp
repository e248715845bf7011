#pragma once
// A PieceRunner that runs every piece on a thread of its own, last piece
// first: what the engine computes over pieces must not change under it.
#include <cstddef>
#include <functional>
#include <thread>
#include <vector>

#include "engine/piece_runner.hpp"

namespace sspc::test {

// Counts in `runs` the calls that had more than one piece.
inline engine::PieceRunner backwards_on_threads(std::size_t& runs) {
  return [&runs](std::size_t pieces, const std::function<void(std::size_t)>& body) {
    runs += pieces > 1;
    std::vector<std::thread> threads;
    for (std::size_t k = pieces; k-- > 0;) threads.emplace_back([&body, k] { body(k); });
    for (std::thread& t : threads) t.join();
  };
}

}  // namespace sspc::test
