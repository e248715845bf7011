// Tile payloads against a fixed valid container: see tile_decoder_harness.hpp.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "tests/fuzz/tile_decoder_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Each input is read both ways the seeds stream may be coded.
  for (const bool seed_cells_by_lattice : {false, true}) {
    try {
      sspc::fuzz::decode_and_sample({data, size}, seed_cells_by_lattice);
    } catch (const sspc::Error&) {
    } catch (const std::logic_error&) {
      __builtin_trap();
    }
  }
  return 0;
}
