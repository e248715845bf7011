// libFuzzer entry: arbitrary bytes to the LAZ chunk, chunk table and
// record reader decoders (see laz_reader_harness.hpp).
#include <cstddef>
#include <cstdint>

#include "laz_reader_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sspc::io::laz::fuzz::feed_laz_reader(data, size);
  return 0;
}
