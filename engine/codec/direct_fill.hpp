#pragma once
// The points a tile's direct stream stands for beyond those it codes
// (DirectHead::filled): a lattice cell holds every input point that falls
// in it and a sweep drops a point next to the one before, so a dense part
// coded directly would decode sparser than the input. The decoder puts the
// missing points back beside the coded ones, each a short way toward a
// coded neighbour, where the input's structure (a scan line, a ring, a
// surface) runs; docs/format.md pins the rule.
#include <cstddef>
#include <span>
#include <vector>

#include "engine/codec/tile_header.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

// Appends `filled` points to out, shared over the `coded` direct points
// (x, y, z each, in their decoded order) by how many other coded points lie
// within two steps of each (evenly when none has any): with w_i the weight
// of point i and W_i that of those before it, point i gets
// floor((W_i + w_i)·filled/W) − floor(W_i·filled/W). They start from the
// centroid of the point and its six nearest neighbours within two steps and
// go a quarter of the way toward each in turn (an eighth on the next round,
// a twelfth on the one after, ...), or a quarter step along +x, −x, +y, −y,
// +z, −z where it has none; each is clamped into the region.
// run: how the neighbour visits run, at once or in turn (the points are
// the same).
void fill_direct_points(std::span<const double> coded, std::size_t filled, double step, const TileHeader& header,
                        std::vector<double>& out, const PieceRunner& run = {});

}  // namespace sspc::engine
