#pragma once
// An order of a tile's points that depends on the points alone, not on the
// order they came in: own points first, then halo points, each part sorted
// by the Morton code of its cell over the points' box, ties broken by the
// exact coordinates and then by the caller's order of points at one
// position (normals, attributes). The seed selection, the spacing samples
// and every stage after them walk the points by index, so a tile coded in
// this order gives the same bytes for any permutation of its points.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace sspc::engine {

// Whether point a goes before point b where both sit at one position; a
// strict weak order. Points it cannot tell apart are equal in every way
// that counts, so their order among themselves does not matter.
using CopyOrder = std::function<bool(std::uint32_t a, std::uint32_t b)>;

// order[k] is the index in xyz of the point that goes k-th; [0, own) stay
// the own points. Null copy_order: copies stay as they came.
std::vector<std::uint32_t> canonical_order(std::span<const double> xyz, std::size_t own,
                                           const CopyOrder& copy_order = nullptr);

}  // namespace sspc::engine
