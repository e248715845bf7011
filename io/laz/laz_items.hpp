#pragma once
// What a LAZ file's "laszip encoded" VLR says about its point records:
// the compressor, the chunk size and the list of items (type, size,
// version) that make up one record, in record order. Shared by the
// pointwise item codecs (versions 1 and 2, point formats 0-5) and the
// layered ones (version 3, point formats 6-10).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sspc::io::laz {

enum class ItemType : std::uint16_t {
  Byte = 0,          // extra bytes, pointwise
  Short = 1,         // obsolete
  Integer = 2,       // obsolete
  Long = 3,          // obsolete
  Float = 4,         // obsolete
  Double = 5,        // obsolete
  Point10 = 6,       // the 20 bytes of point format 0
  GpsTime11 = 7,     // f64 GPS time
  Rgb12 = 8,         // u16 red, green, blue
  WavePacket13 = 9,  // 29 bytes of wave packet descriptor
  Point14 = 10,      // the 30 bytes of point format 6
  Rgb14 = 11,        // layered RGB
  RgbNir14 = 12,     // layered RGB and NIR
  WavePacket14 = 13, // layered wave packet
  Byte14 = 14,       // layered extra bytes
};

struct LazItem {
  ItemType type = ItemType::Byte;
  std::uint16_t size = 0;     // bytes of the record it covers
  std::uint16_t version = 0;  // 1, 2 (pointwise) or 3, 4 (layered)
  bool operator==(const LazItem&) const = default;
};

enum class LazCompressor : std::uint16_t { None = 0, Pointwise = 1, PointwiseChunked = 2, LayeredChunked = 3 };

// Chunk size of a file whose chunks vary in size (COPC): each chunk's
// point count is in the chunk table.
inline constexpr std::uint32_t kVariableChunkSize = 0xFFFFFFFFu;

struct LazVlr {
  LazCompressor compressor = LazCompressor::PointwiseChunked;
  std::uint16_t coder = 0;  // 0: arithmetic, the only one defined
  std::uint8_t version_major = 2, version_minor = 4;
  std::uint16_t version_revision = 0;
  std::uint32_t options = 0;
  std::uint32_t chunk_size = 50000;
  std::int64_t special_evlr_count = -1;
  std::int64_t special_evlr_offset = -1;
  std::vector<LazItem> items;
  bool operator==(const LazVlr&) const = default;
};

// Where a failing chunk is, for error messages: "<file>: chunk 12 (byte
// offset 123456)".
struct ChunkContext {
  std::string file;
  std::size_t chunk = 0;
  std::uint64_t offset = 0;
  std::string describe() const;
};

}  // namespace sspc::io::laz
