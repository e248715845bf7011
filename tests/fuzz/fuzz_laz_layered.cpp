// Arbitrary bytes as one layered LAZ chunk (point formats 6-10, item
// versions 3 and 4, 0-3 extra bytes): the decoder either fills every record
// or throws sspc::Error. Input: byte 0 picks the item list (bits 0-2 the
// format 6 + n mod 5, bits 3-4 the extra bytes, bit 5 version 4, bit 6
// positions only), bytes 1-2 the point count (LE, at most 65535), the rest
// is the chunk.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "error/error.hpp"
#include "io/laz/laz_layered_chunk.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sspc::io::laz;
  if (size < 3) return 0;
  const int format = 6 + (data[0] & 7) % 5;
  const auto extra = static_cast<std::uint16_t>((data[0] >> 3) & 3);
  const std::uint16_t version = (data[0] & 0x20) ? 4 : 3;
  const std::size_t points = data[1] | static_cast<std::size_t>(data[2]) << 8;
  std::vector<LazItem> items{{ItemType::Point14, 30, version}};
  if (format == 7) items.push_back({ItemType::Rgb14, 6, version});
  if (format == 8 || format == 10) items.push_back({ItemType::RgbNir14, 8, version});
  if (format >= 9) items.push_back({ItemType::WavePacket14, 29, version});
  if (extra != 0) items.push_back({ItemType::Byte14, extra, version});
  std::size_t record_size = 0;
  for (const LazItem& item : items) record_size += item.size;
  std::vector<std::uint8_t> records(points * record_size);
  const std::vector<std::uint8_t> chunk(data + 3, data + size);
  LayeredSelection selection;
  if (data[0] & 0x40) selection = LayeredSelection::positions();
  try {
    decode_layered_chunk(items, chunk, points, records, ChunkContext{"fuzz", 0, 0}, selection);
  } catch (const sspc::Error&) {
  }
  return 0;
}
