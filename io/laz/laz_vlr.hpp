#pragma once
// The "laszip encoded" VLR (user id "laszip encoded", record id 22204):
// its payload read and checked against the point format and record length
// the LAS header declares, and written for new files. Payload layout, all
// little-endian:
//   0 compressor u16, 2 coder u16, 4 version major u8, 5 minor u8,
//   6 revision u16, 8 options u32, 12 chunk size u32,
//   16 special EVLR count i64, 24 special EVLR offset i64,
//   32 item count u16, 34 items: type u16, size u16, version u16 each.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "io/laz/laz_items.hpp"

namespace sspc::io::laz {

inline constexpr const char* kLazVlrUserId = "laszip encoded";
inline constexpr std::uint16_t kLazVlrRecordId = 22204;
inline constexpr std::uint32_t kLazDefaultChunkSize = 50000;

// Decodes the VLR payload and checks it: compressor and coder known,
// chunk size not 0, the items a known type and version each, in the order
// and with the sizes point format `point_format` (0..10) defines, extra
// bytes last, and their sizes summing to `record_length`. Throws
// VersionUnsupported (unknown compressor, coder, item or version) or
// Corrupted (sizes, order), naming `name`.
LazVlr decode_laz_vlr(std::span<const std::uint8_t> payload, std::uint8_t point_format,
                      std::uint16_t record_length, const std::string& name);

// The payload bytes of `vlr` (34 + 6 per item).
std::vector<std::uint8_t> encode_laz_vlr(const LazVlr& vlr);

// The VLR sspc writes for records of `point_format` and `record_length`:
// items version 2, pointwise chunked, for formats 0-5; version 3, layered,
// for 6-10; extra bytes as one Byte (Byte14) item. Version 3.4 r0.
LazVlr default_laz_vlr(std::uint8_t point_format, std::uint16_t record_length,
                       std::uint32_t chunk_size = kLazDefaultChunkSize);

// Bytes of one record that `items` cover.
std::size_t laz_record_length(const std::vector<LazItem>& items);

}  // namespace sspc::io::laz
