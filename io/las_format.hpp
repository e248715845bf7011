#pragma once
// The ASPRS LAS 1.0-1.4 public header block and record sizes, shared by the
// LAS reader and writer so both sides use one table. All fields are
// little-endian. Offsets in the header (bytes from the start of the file):
//   0 "LASF", 4 file source id u16, 6 global encoding u16, 8 GUID 16 bytes,
//   24 version major u8, 25 minor u8, 26 system identifier char[32],
//   58 generating software char[32], 90 day u16, 92 year u16,
//   94 header size u16, 96 offset to point data u32, 100 VLR count u32,
//   104 point format u8, 105 record length u16, 107 legacy count u32,
//   111 legacy count by return u32[5], 131 scale f64[3], 155 offset f64[3],
//   179 max x, min x, max y, min y, max z, min z f64 (227 bytes to here);
//   1.3: 227 waveform data start u64 (235); 1.4: 235 first EVLR u64,
//   243 EVLR count u32, 247 point count u64, 255 count by return u64[15]
//   (375).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "io/source_metadata.hpp"

namespace sspc::io {

inline constexpr std::uint8_t kLasMaxPointFormat = 10;
// Standard record length of point formats 0..10; records may be longer
// (extra bytes), never shorter.
inline constexpr std::array<std::uint16_t, 11> kLasRecordLength{
    20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
// Point format ids with this bit set are LASzip-compressed (LAZ).
inline constexpr std::uint8_t kLasCompressedBit = 0x80;
inline constexpr std::size_t kLasVlrHeaderSize = 54;
inline constexpr std::size_t kLasEvlrHeaderSize = 60;
inline constexpr std::size_t kLasMaxHeaderSize = 375;
// LAS 1.0 puts these two bytes between the VLRs and the point data.
inline constexpr std::array<std::uint8_t, 2> kLas10DataStart{0xDD, 0xCC};
// The byte of a point record holding return number and number of returns.
inline constexpr std::size_t kLasReturnByte = 14;

// Header size that LAS 1.<minor> defines.
std::uint16_t las_header_size(std::uint8_t minor);
// The lowest LAS 1.<minor> that defines `point_format`.
std::uint8_t las_min_minor(std::uint8_t point_format);

// The header fields sspc reads and writes (the GUID and dates are written
// as zeros and not kept).
struct LasHeader {
  LasFrame frame;                  // version, format, scale, offset, strings
  std::uint16_t header_size = 0;
  std::uint32_t point_data_offset = 0;
  std::uint32_t vlr_count = 0;
  std::uint16_t record_length = 0;
  std::uint64_t point_count = 0;  // the 1.4 field when present, else legacy
  std::array<std::uint64_t, 15> count_by_return{};
  std::array<double, 3> min{}, max{};
  std::uint64_t first_evlr_offset = 0;  // 1.4
  std::uint32_t evlr_count = 0;         // 1.4
  bool compressed = false;              // LAZ: the point format's top bit
};

// Decodes the public header from its first bytes (at least 227, up to 375)
// and checks it: signature, version, header size, point format and record
// length, scale and offset. Records (VLRs) are not read here. A LAZ
// header reads as its LAS one with `compressed` set. Throws Corrupted,
// VersionUnsupported or Truncated naming `name` and the byte offset.
LasHeader decode_las_header(std::span<const std::uint8_t> bytes,
                            const std::string& name);

// The header_size bytes of `header`, with the legacy counts filled where
// the version and format allow them.
std::vector<std::uint8_t> encode_las_header(const LasHeader& header);

}  // namespace sspc::io
