#pragma once
// Puts an array of fixed-width records into a new order: record k becomes
// what record order[k] was. order_in_place walks each cycle of the
// permutation once, holding one record aside, so the array needs no second
// copy: a tile's coordinates reordered through a copy cost a fresh
// allocation of their size per tile, whose pages all faulted in again under
// an allocator that unmaps large blocks when they are freed.
// order_by_component needs a column of one value per record, and is faster.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "error/error.hpp"

namespace sspc::io {

namespace detail {

// The cycle walk, for records of `width` values; Width, when not 0, is that
// width known at compile time, so a record's copy is a few moves inline
// rather than a call (a tile's coordinates, three doubles a record, are
// reordered so).
template <std::size_t Width, class T>
void walk_cycles(std::span<T> values, std::size_t width, std::span<const std::uint32_t> order) {
  const std::size_t n = order.size();
  const std::size_t w = Width != 0 ? Width : width;
  const auto copy_record = [&](const T* from, T* to) {
    if constexpr (Width != 0)
      for (std::size_t k = 0; k < Width; ++k) to[k] = from[k];
    else
      std::copy_n(from, w, to);
  };
  std::vector<bool> placed(n, false);
  std::vector<T> held(w);
  for (std::size_t start = 0; start < n; ++start) {
    if (placed[start]) continue;
    copy_record(&values[start * w], held.data());
    std::size_t at = start;
    for (;;) {
      placed[at] = true;
      const std::size_t from = order[at];
      if (from == start) break;
      if (from >= n || placed[from]) throw Error(ErrorCode::Internal, "reordering by an order that is not a permutation");
      copy_record(&values[from * w], &values[at * w]);
      at = from;
    }
    copy_record(held.data(), &values[at * w]);
  }
}

}  // namespace detail

// `values` holds order.size() records of `width` values each; `order` must
// be a permutation of [0, order.size()) (Internal otherwise, with `values`
// partly moved).
template <class T>
void order_in_place(std::span<T> values, std::size_t width, std::span<const std::uint32_t> order) {
  const std::size_t n = order.size();
  if (values.size() != n * width)
    throw Error(ErrorCode::Internal, "reordering " + std::to_string(values.size()) + " values as " +
                                         std::to_string(n) + " records of " + std::to_string(width));
  if (width == 3) return detail::walk_cycles<3>(values, width, order);
  if (width == 1) return detail::walk_cycles<1>(values, width, order);
  detail::walk_cycles<0>(values, width, order);
}

// The same order for records of `width` interleaved values, gathered one
// value of a record at a time (all x, then all y, ...) through a scratch
// column of order.size() values: the cycle walk's steps are a chain of
// cache misses, a gather's reads do not wait on each other (a tile's
// coordinates reorder about four times as fast so). The scratch is a
// width-th of the records. `order` must be a permutation of
// [0, order.size()) (Internal otherwise, with `values` untouched).
template <class T>
void order_by_component(std::span<T> values, std::size_t width, std::span<const std::uint32_t> order) {
  const std::size_t n = order.size();
  if (values.size() != n * width)
    throw Error(ErrorCode::Internal, "reordering " + std::to_string(values.size()) + " values as " +
                                         std::to_string(n) + " records of " + std::to_string(width));
  std::vector<bool> seen(n, false);
  for (const std::uint32_t from : order) {
    if (from >= n || seen[from]) throw Error(ErrorCode::Internal, "reordering by an order that is not a permutation");
    seen[from] = true;
  }
  std::vector<T> column(n);
  for (std::size_t c = 0; c < width; ++c) {
    for (std::size_t k = 0; k < n; ++k) column[k] = values[std::size_t{order[k]} * width + c];
    for (std::size_t k = 0; k < n; ++k) values[k * width + c] = column[k];
  }
}

}  // namespace sspc::io
