// Arbitrary bytes as a SourceMetadata blob: parse either throws
// sspc::Error or returns metadata that serializes back to the same bytes.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "error/error.hpp"
#include "io/source_metadata.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sspc::io::SourceMetadata metadata;
  try {
    metadata = sspc::io::parse_source_metadata({data, size}, "fuzz");
  } catch (const sspc::Error&) {
    return 0;
  }
  const std::vector<std::uint8_t> again = sspc::io::serialize_source_metadata(metadata);
  if (again != std::vector<std::uint8_t>(data, data + size)) __builtin_trap();
  return 0;
}
