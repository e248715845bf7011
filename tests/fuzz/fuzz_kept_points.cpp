// Arbitrary bytes as the payload of a tile of kept points (after its tile
// header): decoding either gives exactly the points the payload declares,
// each a cell whose decoded position is finite, or throws sspc::Error.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "engine/codec/direct_lattice.hpp"
#include "engine/codec/kept_points.hpp"
#include "error/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const std::span<const std::uint8_t> bytes(data, size);
    const auto decoded = sspc::engine::decode_kept_points(bytes, "fuzz tile");
    if (decoded.cells.size() != sspc::engine::kept_points_head(bytes, "fuzz tile").points) __builtin_trap();
    sspc::engine::TileHeader header;
    header.region_max = {1e6, 1e6, 1e6};
    const sspc::engine::DirectLattice lattice(header, 0.01);
    for (const sspc::engine::DirectCell& c : decoded.cells) {
      double p[3];
      lattice.position(c, p);
      if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) __builtin_trap();
    }
  } catch (const sspc::Error&) {
  } catch (const std::logic_error&) {
    __builtin_trap();
  }
  return 0;
}
