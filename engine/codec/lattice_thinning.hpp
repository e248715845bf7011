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

// Keeps `fraction` (clamped to [0, 1]) of xyz's points from point `first`
// on, evenly along their order: the k-th of them (from 0) stays when
// floor((k + 1/2) · fraction) steps up from floor((k - 1/2) · fraction), so
// any run of n points keeps n · fraction of them, to within one. The
// direct points decode in a spatial order (the occupancy tree's cells, a
// sweep's points along its rings), so an even share of that order is an
// even share of space; and unlike a lattice it keeps the same share of a
// line of points as of a sheet, so a scaled density thins every part of a
// cloud alike.
void thin_in_order(std::vector<double>& xyz, std::size_t first, double fraction);

}  // namespace sspc::engine
