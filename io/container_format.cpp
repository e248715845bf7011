#include "io/container_format.hpp"

#include <algorithm>
#include <cmath>

#include "io/byte_order.hpp"
#include "io/checksum.hpp"

namespace sspc::io {
namespace {

void put_doubles(std::uint8_t* out, const std::array<double, 3>& v) {
  for (int k = 0; k < 3; ++k) store_le<double>(out + 8 * k, v[k]);
}

std::array<double, 3> get_doubles(const std::uint8_t* in) {
  return {load_le<double>(in), load_le<double>(in + 8),
          load_le<double>(in + 16)};
}

}  // namespace

std::string bbox_problem(const std::array<double, 3>& bbox_min,
                         const std::array<double, 3>& bbox_max) {
  static constexpr const char* kAxis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(bbox_min[k]) || !std::isfinite(bbox_max[k])) {
      return std::string("bounding box ") + kAxis[k] + " is not finite";
    }
    if (bbox_min[k] > bbox_max[k]) {
      return std::string("bounding box is inverted in ") + kAxis[k];
    }
  }
  return {};
}

std::string container_header_problem(const ContainerHeader& header) {
  for (double v : header.origin) {
    if (!std::isfinite(v)) return "origin is not finite";
  }
  if (!std::isfinite(header.scale) || !(header.scale > 0)) {
    return "scale is not a finite positive number";
  }
  return bbox_problem(header.bbox_min, header.bbox_max);
}

void encode_file_header(const ContainerHeader& header, const BlobSizes& sizes,
                        std::uint64_t checksum,
                        std::span<std::uint8_t, kFileHeaderSize> out) {
  std::uint8_t* p = out.data();
  std::copy(kContainerMagic.begin(), kContainerMagic.end(), p);
  store_le<std::uint32_t>(p + 8, sizes.attributes > 0 ? kContainerVersion : kVersionWithoutAttributes);
  store_le<std::uint32_t>(p + 12, 0);
  put_doubles(p + 16, header.origin);
  store_le<double>(p + 40, header.scale);
  put_doubles(p + 48, header.bbox_min);
  put_doubles(p + 72, header.bbox_max);
  store_le<std::uint64_t>(p + 96, header.input_point_count);
  store_le<std::uint32_t>(p + 104, sizes.parameters);
  store_le<std::uint32_t>(p + 108, sizes.dictionary);
  store_le<std::uint32_t>(p + 112, sizes.metadata);
  store_le<std::uint32_t>(p + 116, sizes.attributes);
  store_le<std::uint64_t>(p + kHeaderChecksumOffset, checksum);
}

FileHeaderFields decode_file_header(
    std::span<const std::uint8_t, kFileHeaderSize> bytes) {
  const std::uint8_t* p = bytes.data();
  FileHeaderFields f;
  std::copy(p, p + 8, f.magic.begin());
  f.version = load_le<std::uint32_t>(p + 8);
  f.flags = load_le<std::uint32_t>(p + 12);
  f.header.origin = get_doubles(p + 16);
  f.header.scale = load_le<double>(p + 40);
  f.header.bbox_min = get_doubles(p + 48);
  f.header.bbox_max = get_doubles(p + 72);
  f.header.input_point_count = load_le<std::uint64_t>(p + 96);
  f.parameters_size = load_le<std::uint32_t>(p + 104);
  f.dictionary_size = load_le<std::uint32_t>(p + 108);
  f.metadata_size = load_le<std::uint32_t>(p + 112);
  f.reserved = load_le<std::uint32_t>(p + 116);
  f.checksum = load_le<std::uint64_t>(p + kHeaderChecksumOffset);
  return f;
}

std::uint64_t file_header_checksum(
    std::span<const std::uint8_t, kFileHeaderSize> header,
    std::span<const std::uint8_t> parameters,
    std::span<const std::uint8_t> dictionary,
    std::span<const std::uint8_t> metadata,
    std::span<const std::uint8_t> attributes) {
  Xxh64 hash;
  hash.update(header.first<kHeaderChecksumOffset>());
  hash.update(parameters);
  hash.update(dictionary);
  hash.update(metadata);
  hash.update(attributes);
  return hash.digest();
}

void encode_tile_frame_header(std::uint32_t tile_number,
                              std::span<std::uint8_t, kTileFrameHeaderSize> out) {
  std::copy(kTileFrameMagic.begin(), kTileFrameMagic.end(), out.data());
  store_le<std::uint32_t>(out.data() + 4, tile_number);
}

void encode_tile_index_entry(const TileIndexEntry& entry,
                             std::span<std::uint8_t, kTileIndexEntrySize> out) {
  std::uint8_t* p = out.data();
  put_doubles(p, entry.bbox_min);
  put_doubles(p + 24, entry.bbox_max);
  store_le<std::uint64_t>(p + 48, entry.offset);
  store_le<std::uint64_t>(p + 56, entry.size);
  store_le<std::uint64_t>(p + 64, entry.point_count);
  store_le<std::uint32_t>(p + 72, entry.seed_count);
  store_le<std::uint32_t>(p + 76, entry.direct_count);
  store_le<std::uint64_t>(p + 80, entry.checksum);
}

TileIndexEntry decode_tile_index_entry(
    std::span<const std::uint8_t, kTileIndexEntrySize> bytes) {
  const std::uint8_t* p = bytes.data();
  TileIndexEntry e;
  e.bbox_min = get_doubles(p);
  e.bbox_max = get_doubles(p + 24);
  e.offset = load_le<std::uint64_t>(p + 48);
  e.size = load_le<std::uint64_t>(p + 56);
  e.point_count = load_le<std::uint64_t>(p + 64);
  e.seed_count = load_le<std::uint32_t>(p + 72);
  e.direct_count = load_le<std::uint32_t>(p + 76);
  e.checksum = load_le<std::uint64_t>(p + 80);
  return e;
}

void encode_footer(std::uint64_t index_offset, std::uint64_t tile_count,
                   std::uint64_t index_checksum,
                   std::span<std::uint8_t, kFooterSize> out) {
  std::uint8_t* p = out.data();
  store_le<std::uint64_t>(p, index_offset);
  store_le<std::uint64_t>(p + 8, tile_count);
  store_le<std::uint64_t>(p + 16, index_checksum);
  store_le<std::uint32_t>(p + 24, 0);
  std::copy(kFooterMagic.begin(), kFooterMagic.end(), p + 28);
}

FooterFields decode_footer(std::span<const std::uint8_t, kFooterSize> bytes) {
  const std::uint8_t* p = bytes.data();
  FooterFields f;
  f.index_offset = load_le<std::uint64_t>(p);
  f.tile_count = load_le<std::uint64_t>(p + 8);
  f.index_checksum = load_le<std::uint64_t>(p + 16);
  f.reserved = load_le<std::uint32_t>(p + 24);
  std::copy(p + 28, p + 32, f.magic.begin());
  return f;
}

}  // namespace sspc::io
