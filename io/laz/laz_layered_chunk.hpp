#pragma once
// One chunk of LASzip's layered point records (compressor 3, LAS 1.4 point
// formats 6-10): item Point14 [+ Rgb14 | RgbNir14] [+ WavePacket14]
// [+ Byte14], item version 3 (or 4, which differs only in how the
// scanner-channel context reaches the items after Point14; 2 is read as 3).
//
// A chunk holds, in order:
//   the first point, raw: record_size bytes, as in an uncompressed file;
//   u32 LE point count of the chunk (the first point included);
//   u32 LE byte count of every layer, item by item: Point14 has 9 layers
//     (channel/returns/xy, z, classification, flags, intensity, scan
//     angle, user data, point source, GPS time), Rgb14 1, RgbNir14 2 (rgb,
//     nir), WavePacket14 1, Byte14 one per byte;
//   the layers' bytes, in the same order, each its own arithmetic-coded
//   stream.
// A field that never changes in a chunk has a zero-byte layer, and a
// reader that does not want a field skips its layer unread (see
// LayeredSelection).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "io/laz/laz_items.hpp"

namespace sspc::io::laz {

// The fields a decoder reads. A field left out keeps, in every record of
// the chunk, the value of the chunk's first point; its layer is not read.
// x, y, returns and the scanner channel are always decoded (every other
// field depends on them).
struct LayeredSelection {
  bool z = true;
  bool classification = true;
  bool flags = true;
  bool intensity = true;
  bool scan_angle = true;
  bool user_data = true;
  bool point_source = true;
  bool gps_time = true;
  bool rgb = true;
  bool nir = true;
  bool wave_packet = true;
  bool extra_bytes = true;

  // Only x, y, z (and returns, scanner channel).
  static LayeredSelection positions() {
    LayeredSelection s;
    s.classification = s.flags = s.intensity = s.scan_angle = s.user_data = false;
    s.point_source = s.gps_time = s.rgb = s.nir = s.wave_packet = s.extra_bytes = false;
    return s;
  }
};

// Decodes one chunk of layered items (Point14 v3 [+ Rgb14 v3 | RgbNir14 v3]
// [+ WavePacket14 v3] [+ Byte14 v3]) into point_count raw LAS point
// records laid out as in an uncompressed LAS file (record size = sum of
// item sizes), into `records` (point_count * record size bytes). Throws sspc::Error
// Corrupted/Truncated naming where.describe() and what went wrong, VersionUnsupported for an item
// list it does not decode, InvalidArgument when `records` has the wrong size.
void decode_layered_chunk(const std::vector<LazItem>& items, std::span<const std::uint8_t> chunk,
                          std::size_t point_count, std::span<std::uint8_t> records,
                          const ChunkContext& where);
void decode_layered_chunk(const std::vector<LazItem>& items, std::span<const std::uint8_t> chunk,
                          std::size_t point_count, std::span<std::uint8_t> records,
                          const ChunkContext& where, const LayeredSelection& selection);

// The bytes of the chunk of `point_count` points that starts `bytes`, from
// its head (the raw first point, the point count, the layers' byte counts;
// `bytes` may end after it): the caller checks that they fit. Throws
// Truncated when `bytes` end inside the head, Corrupted when the chunk's
// count is not `point_count`, naming `where`.
std::uint64_t layered_chunk_extent(const std::vector<LazItem>& items, std::span<const std::uint8_t> bytes,
                                   std::size_t point_count, const ChunkContext& where);

// The chunk of `point_count` records (each the sum of the item sizes) in
// the layout above, as LASzip writes it. Throws InvalidArgument for an item
// list it does not encode or `records` of the wrong size.
std::vector<std::uint8_t> encode_layered_chunk(const std::vector<LazItem>& items,
                                               std::span<const std::uint8_t> records,
                                               std::size_t point_count);

}  // namespace sspc::io::laz
