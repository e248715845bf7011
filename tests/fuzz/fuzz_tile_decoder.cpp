// Tile payloads against a fixed valid container: see tile_decoder_harness.hpp.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "tests/fuzz/tile_decoder_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    sspc::fuzz::decode_and_sample({data, size});
  } catch (const sspc::Error&) {
  } catch (const std::logic_error&) {
    __builtin_trap();
  }
  return 0;
}
