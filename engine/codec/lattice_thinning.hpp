#pragma once
// Direct points at a requested density: they are coded points, not a
// surface, so a coarser output keeps a subset of them, at most one per cell
// of a cubic lattice of the requested step. The lattice is anchored at the
// file's origin (0, 0, 0), not at a tile's, so the cells are the same
// whichever tiles are decoded and the density is even across tile borders.
#include <cstddef>
#include <vector>

namespace sspc::engine {

// Keeps, of xyz's points from point `first` on (3 doubles each), the one
// nearest its cell's centre in every occupied cell of side `step` (ties: the
// earlier), in their order; the points before `first` stay as they are. A
// step so fine that a cell index would not be exact in a double keeps every
// point: such cells are finer than the coordinates' own resolution.
void thin_on_lattice(std::vector<double>& xyz, std::size_t first, double step);

}  // namespace sspc::engine
