// Arbitrary bytes as a .sspc container: opening either validates the file
// or throws sspc::Error; every tile then reads or throws sspc::Error on its
// own, and a payload and attribute section that read fill the frame its
// index entry gives.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "error/error.hpp"
#include "io/container_format.hpp"
#include "io/container_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto reader = sspc::io::ContainerReader::from_bytes(
        std::vector<std::uint8_t>(data, data + size), "fuzz");
    for (std::size_t i = 0; i < reader.tile_count(); ++i) {
      try {
        const auto payload = reader.read_tile_payload(i);
        const bool attributes = !reader.attributes().empty();
        const std::size_t framing =
            attributes ? sspc::io::kAttributeFrameHeaderSize + 8 : sspc::io::kTileFrameHeaderSize;
        const auto section = reader.read_tile_attribute_section(i);
        if (payload.size() + section.size() + framing != reader.tile(i).size) {
          __builtin_trap();
        }
      } catch (const sspc::Error&) {
      }
    }
  } catch (const sspc::Error&) {
  }
  return 0;
}
