#pragma once
#include <cstdint>

namespace sspc::bench {

// Encoding (mode choice included) and decoding of `points` lattice cells of
// a smooth surface by engine/coding/lattice_point_coder, with bits per cell.
void register_lattice_benchmarks(std::uint64_t points);

}  // namespace sspc::bench
