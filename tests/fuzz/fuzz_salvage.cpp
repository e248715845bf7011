// Arbitrary bytes as a damaged .sspc container, salvaged: opening it
// tolerating its index either validates the header and blobs or throws
// sspc::Error; a file whose index is unusable is then scanned frame by
// frame, past damaged frames (streaming/salvage.hpp). The scan must account
// for every tile the reader then holds (recovered or lost), and each
// recovered tile must read back from its entry, since its frame decoded
// from those same bytes.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "error/error.hpp"
#include "io/byte_source.hpp"
#include "io/container_reader.hpp"
#include "streaming/salvage.hpp"
#include "streaming/tile_reading.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    auto reader = sspc::io::ContainerReader::from_source_tolerating_index(
        sspc::io::memory_source(std::vector<std::uint8_t>(data, data + size), "fuzz"));
    if (reader.index_problem().empty()) return 0;
    const sspc::streaming::DecodingContext context = sspc::streaming::decoding_context(reader);
    const sspc::streaming::SalvageReport report = sspc::streaming::salvage_tiles(reader, context);
    std::size_t accounted = report.tiles;
    for (const auto& run : report.lost) accounted += run.last - run.first + 1;
    if (accounted != reader.tile_count()) __builtin_trap();
    for (std::size_t t = 0; t < reader.tile_count(); ++t) {
      if (!reader.lost_reason(t).empty()) continue;
      try {
        reader.read_tile_payload(t);
      } catch (const sspc::Error&) {
        __builtin_trap();
      }
    }
    sspc::streaming::salvage_summary("fuzz", report);
  } catch (const sspc::Error&) {
  }
  return 0;
}
