#pragma once
// Puts an array of fixed-width records into a new order where it lies:
// record k becomes what record order[k] was. Each cycle of the permutation
// is walked once, holding one record aside, so the array needs no second
// copy: a tile's coordinates reordered through a copy cost a fresh
// allocation of their size per tile, whose pages all faulted in again under
// an allocator that unmaps large blocks when they are freed.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "error/error.hpp"

namespace sspc::io {

// `values` holds order.size() records of `width` values each; `order` must
// be a permutation of [0, order.size()) (Internal otherwise, with `values`
// partly moved).
template <class T>
void order_in_place(std::span<T> values, std::size_t width, std::span<const std::uint32_t> order) {
  const std::size_t n = order.size();
  if (values.size() != n * width)
    throw Error(ErrorCode::Internal, "reordering " + std::to_string(values.size()) + " values as " +
                                         std::to_string(n) + " records of " + std::to_string(width));
  std::vector<bool> placed(n, false);
  std::vector<T> held(width);
  for (std::size_t start = 0; start < n; ++start) {
    if (placed[start]) continue;
    std::copy_n(&values[start * width], width, held.begin());
    std::size_t at = start;
    for (;;) {
      placed[at] = true;
      const std::size_t from = order[at];
      if (from == start) break;
      if (from >= n || placed[from]) throw Error(ErrorCode::Internal, "reordering by an order that is not a permutation");
      std::copy_n(&values[from * width], width, &values[at * width]);
      at = from;
    }
    std::copy_n(held.begin(), width, &values[at * width]);
  }
}

}  // namespace sspc::io
