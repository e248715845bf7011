#pragma once
// The encoder's dart throwing places every seed at least R from the others,
// and quantizing a seed to its cell moves it by at most half a cell
// diagonal. A decoder that finds two seeds much closer than that holds a
// tile no encoder wrote; refusing it bounds every per-seed neighbourhood
// (normal prediction, competing patches) by a constant, so a hostile tile
// of densely packed seeds cannot make decoding quadratic.
#include <cstddef>
#include <optional>
#include <span>

#include "engine/codec/seed_record.hpp"

namespace sspc::engine {

// The smallest distance, in seed cells, that any encoder output keeps
// between two seeds of a tile: R / seed_step less a two-cell margin (the
// quantization moves a pair together by at most sqrt(3) cells).
double min_seed_separation_cells(double radius, double seed_step);

// The index of a record that lies closer than `min_cells` to an earlier
// one (the first such), or nothing when all are far enough apart. Linear
// in the records: buckets of about min_cells, which a valid tile fills with
// a few seeds at most.
std::optional<std::size_t> find_crowded_seed(std::span<const SeedRecord> records, double min_cells);

}  // namespace sspc::engine
