#pragma once
// The byte layout of a .sspc container, version 5 (docs/format.md is the
// normative text; these constants and codecs follow it field by field).
//
//   file = FileHeader | parameters | dictionary | metadata | TileFrame* | TileIndex | Footer
//
// All integers are little-endian, all reals IEEE-754 binary64. The
// parameters and dictionary blobs and the tile payloads are opaque here.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace sspc::io {

// 0x89 and the CR LF / ^Z bytes catch 7-bit and text-mode transfers.
inline constexpr std::array<std::uint8_t, 8> kContainerMagic{
    0x89, 'S', 'S', 'P', 'C', 0x0D, 0x0A, 0x1A};
inline constexpr std::array<std::uint8_t, 4> kTileFrameMagic{'S', 'T', 'I', 'L'};
inline constexpr std::array<std::uint8_t, 4> kFooterMagic{'S', 'S', 'P', 'E'};
// A file with attributes is version 6: the attribute blob's size in the
// header's last reserved field, and each frame's payload followed by its
// attribute section. A file without attributes is written as version 5,
// byte for byte what a version 5 writer makes.
inline constexpr std::uint32_t kContainerVersion = 6;
inline constexpr std::uint32_t kVersionWithoutAttributes = 5;
inline constexpr std::uint32_t kFirstAttributeVersion = 6;
// A version 6 frame header: magic, tile number, u32 payload size G.
inline constexpr std::size_t kAttributeFrameHeaderSize = 12;
inline constexpr std::uint32_t kMaxAttributeBlobSize = std::uint32_t{1} << 20;
// Versions 2 to 5 differ only in their parameters and tile payloads (no
// direct layer in 2, no radius scale before 4, no sensor sweeps before 5)
// and version 2 in the index
// field that version 3 gives the direct point count (reserved there).
inline constexpr std::uint32_t kOldestReadableVersion = 2;

inline constexpr std::size_t kFileHeaderSize = 128;
inline constexpr std::size_t kHeaderChecksumOffset = 120;
inline constexpr std::size_t kTileFrameHeaderSize = 8;
inline constexpr std::size_t kTileIndexEntrySize = 88;
inline constexpr std::size_t kFooterSize = 32;

inline constexpr std::uint32_t kMaxParametersSize = std::uint32_t{1} << 20;
inline constexpr std::uint32_t kMaxDictionarySize = std::uint32_t{64} << 20;
inline constexpr std::uint32_t kMaxMetadataSize = std::uint32_t{1} << 20;
inline constexpr std::uint64_t kMaxTileCount = std::uint64_t{1} << 24;
inline constexpr std::uint64_t kMaxTilePointCount = std::uint64_t{1} << 32;

// The meaning of the file header, without its framing fields.
struct ContainerHeader {
  std::array<double, 3> origin{};  // decoded = origin + scale * quantized
  double scale = 1;                // file units per quantization step
  std::array<double, 3> bbox_min{};  // of the input points
  std::array<double, 3> bbox_max{};
  std::uint64_t input_point_count = 0;

  bool operator==(const ContainerHeader&) const = default;
};

struct TileIndexEntry {
  std::array<double, 3> bbox_min{};  // the tile's own box
  std::array<double, 3> bbox_max{};
  std::uint64_t offset = 0;       // of the frame, from the start of the file
  std::uint64_t size = 0;         // of the frame, its 8-byte header included
  std::uint64_t point_count = 0;  // input points the tile owns
  std::uint32_t seed_count = 0;
  std::uint32_t direct_count = 0;  // points coded directly (version 3; 0 before)
  std::uint64_t checksum = 0;     // XXH64 of the whole frame

  bool operator==(const TileIndexEntry&) const = default;
};

// Every field of the 120-byte file header as stored, before validation.
struct FileHeaderFields {
  std::array<std::uint8_t, 8> magic{};
  std::uint32_t version = 0;
  std::uint32_t flags = 0;
  ContainerHeader header;
  std::uint32_t parameters_size = 0;
  std::uint32_t dictionary_size = 0;
  std::uint32_t metadata_size = 0;
  std::uint32_t reserved = 0;
  std::uint64_t checksum = 0;
};

// The sizes of the three blobs that follow the header, in file order.
struct BlobSizes {
  std::uint32_t parameters = 0;
  std::uint32_t dictionary = 0;
  std::uint32_t metadata = 0;
  std::uint32_t attributes = 0;  // version 6; 0 writes version 5
};

struct FooterFields {
  std::uint64_t index_offset = 0;
  std::uint64_t tile_count = 0;
  std::uint64_t index_checksum = 0;
  std::uint32_t reserved = 0;
  std::array<std::uint8_t, 4> magic{};
};

// Why the reader rejects a header (origin or box not finite, box inverted,
// scale not finite and positive); empty when it is valid.
std::string container_header_problem(const ContainerHeader& header);
// Why the reader rejects a box (not finite, or min > max); empty if valid.
std::string bbox_problem(const std::array<double, 3>& bbox_min,
                         const std::array<double, 3>& bbox_max);

// Writes the header with flags 0 and the given checksum: version 6 when
// sizes.attributes > 0, else version 5.
void encode_file_header(const ContainerHeader& header, const BlobSizes& sizes,
                        std::uint64_t checksum,
                        std::span<std::uint8_t, kFileHeaderSize> out);
FileHeaderFields decode_file_header(
    std::span<const std::uint8_t, kFileHeaderSize> bytes);
// XXH64 of header bytes [0, 120), then the parameters, the dictionary, the
// metadata and the attribute blob (empty before version 6).
std::uint64_t file_header_checksum(
    std::span<const std::uint8_t, kFileHeaderSize> header,
    std::span<const std::uint8_t> parameters,
    std::span<const std::uint8_t> dictionary,
    std::span<const std::uint8_t> metadata,
    std::span<const std::uint8_t> attributes = {});

void encode_tile_frame_header(std::uint32_t tile_number,
                              std::span<std::uint8_t, kTileFrameHeaderSize> out);

// `reserved` is the u32 at byte 76, zero when written.
void encode_tile_index_entry(const TileIndexEntry& entry,
                             std::span<std::uint8_t, kTileIndexEntrySize> out);
TileIndexEntry decode_tile_index_entry(
    std::span<const std::uint8_t, kTileIndexEntrySize> bytes);

void encode_footer(std::uint64_t index_offset, std::uint64_t tile_count,
                   std::uint64_t index_checksum,
                   std::span<std::uint8_t, kFooterSize> out);
FooterFields decode_footer(std::span<const std::uint8_t, kFooterSize> bytes);

}  // namespace sspc::io
