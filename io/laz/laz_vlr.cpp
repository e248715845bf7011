#include "io/laz/laz_vlr.hpp"

#include <array>

#include "error/error.hpp"
#include "io/byte_order.hpp"

namespace sspc::io::laz {
namespace {

constexpr std::size_t kFixedPayload = 34;
constexpr std::size_t kItemBytes = 6;
constexpr std::array<std::uint16_t, 11> kStandardLength{20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

[[noreturn]] void fail(ErrorCode code, const std::string& name, const std::string& what) {
  throw Error(code, name + ": LASzip VLR: " + what);
}

std::uint16_t item_size(ItemType type) {
  switch (type) {
    case ItemType::Point10: return 20;
    case ItemType::GpsTime11: return 8;
    case ItemType::Rgb12: return 6;
    case ItemType::WavePacket13: return 29;
    case ItemType::Point14: return 30;
    case ItemType::Rgb14: return 6;
    case ItemType::RgbNir14: return 8;
    case ItemType::WavePacket14: return 29;
    default: return 0;
  }
}

// The fixed items of a point format, in record order; extra bytes follow.
std::vector<ItemType> format_items(std::uint8_t format) {
  using T = ItemType;
  switch (format) {
    case 0: return {T::Point10};
    case 1: return {T::Point10, T::GpsTime11};
    case 2: return {T::Point10, T::Rgb12};
    case 3: return {T::Point10, T::GpsTime11, T::Rgb12};
    case 4: return {T::Point10, T::GpsTime11, T::WavePacket13};
    case 5: return {T::Point10, T::GpsTime11, T::Rgb12, T::WavePacket13};
    case 6: return {T::Point14};
    case 7: return {T::Point14, T::Rgb14};
    case 8: return {T::Point14, T::RgbNir14};
    case 9: return {T::Point14, T::WavePacket14};
    default: return {T::Point14, T::RgbNir14, T::WavePacket14};
  }
}

bool layered(ItemType type) {
  return type == ItemType::Point14 || type == ItemType::Rgb14 || type == ItemType::RgbNir14 ||
         type == ItemType::WavePacket14 || type == ItemType::Byte14;
}

const char* type_name(ItemType type) {
  switch (type) {
    case ItemType::Byte: return "BYTE";
    case ItemType::Point10: return "POINT10";
    case ItemType::GpsTime11: return "GPSTIME11";
    case ItemType::Rgb12: return "RGB12";
    case ItemType::WavePacket13: return "WAVEPACKET13";
    case ItemType::Point14: return "POINT14";
    case ItemType::Rgb14: return "RGB14";
    case ItemType::RgbNir14: return "RGBNIR14";
    case ItemType::WavePacket14: return "WAVEPACKET14";
    case ItemType::Byte14: return "BYTE14";
    default: return "obsolete";
  }
}

// Versions LASzip defines for each item: 1 and 2 for the pointwise ones
// (the wave packet only 1), 2 to 4 for the layered ones (2 as some
// writers label version 3).
bool known_version(const LazItem& item) {
  switch (item.type) {
    case ItemType::Point10:
    case ItemType::GpsTime11:
    case ItemType::Rgb12:
    case ItemType::Byte:
      return item.version == 1 || item.version == 2;
    case ItemType::WavePacket13:
      return item.version == 1;
    case ItemType::Point14:
    case ItemType::Rgb14:
    case ItemType::RgbNir14:
    case ItemType::WavePacket14:
    case ItemType::Byte14:
      return item.version >= 2 && item.version <= 4;
    default:
      return false;
  }
}

}  // namespace

std::size_t laz_record_length(const std::vector<LazItem>& items) {
  std::size_t n = 0;
  for (const auto& item : items) n += item.size;
  return n;
}

LazVlr decode_laz_vlr(std::span<const std::uint8_t> payload, std::uint8_t point_format,
                      std::uint16_t record_length, const std::string& name) {
  if (payload.size() < kFixedPayload) {
    fail(ErrorCode::Truncated, name, std::to_string(payload.size()) + " bytes, at least " +
                                         std::to_string(kFixedPayload) + " needed");
  }
  const std::uint8_t* p = payload.data();
  LazVlr vlr;
  const std::uint16_t compressor = load_le<std::uint16_t>(p);
  vlr.coder = load_le<std::uint16_t>(p + 2);
  vlr.version_major = p[4];
  vlr.version_minor = p[5];
  vlr.version_revision = load_le<std::uint16_t>(p + 6);
  vlr.options = load_le<std::uint32_t>(p + 8);
  vlr.chunk_size = load_le<std::uint32_t>(p + 12);
  vlr.special_evlr_count = load_le<std::int64_t>(p + 16);
  vlr.special_evlr_offset = load_le<std::int64_t>(p + 24);
  const std::uint16_t count = load_le<std::uint16_t>(p + 32);

  if (compressor < 1 || compressor > 3) {
    fail(ErrorCode::VersionUnsupported, name, "compressor " + std::to_string(compressor) +
                                                  " (known: 1 pointwise, 2 pointwise chunked, 3 layered chunked)");
  }
  vlr.compressor = static_cast<LazCompressor>(compressor);
  if (vlr.coder != 0) {
    fail(ErrorCode::VersionUnsupported, name, "coder " + std::to_string(vlr.coder) + " (only 0, arithmetic, is defined)");
  }
  if (vlr.compressor != LazCompressor::Pointwise && vlr.chunk_size == 0) {
    fail(ErrorCode::Corrupted, name, "chunk size 0");
  }
  if (point_format > 10) {
    fail(ErrorCode::VersionUnsupported, name, "point format " + std::to_string(point_format));
  }
  if (payload.size() != kFixedPayload + kItemBytes * count) {
    fail(ErrorCode::Corrupted, name, std::to_string(count) + " items need " +
                                         std::to_string(kFixedPayload + kItemBytes * count) +
                                         " bytes, the record has " + std::to_string(payload.size()));
  }
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* q = p + kFixedPayload + kItemBytes * i;
    LazItem item;
    const std::uint16_t type = load_le<std::uint16_t>(q);
    if (type > static_cast<std::uint16_t>(ItemType::Byte14)) {
      fail(ErrorCode::VersionUnsupported, name, "item " + std::to_string(i) + ": unknown type " + std::to_string(type));
    }
    item.type = static_cast<ItemType>(type);
    item.size = load_le<std::uint16_t>(q + 2);
    item.version = load_le<std::uint16_t>(q + 4);
    if (!known_version(item)) {
      fail(ErrorCode::VersionUnsupported,
           name, "item " + std::to_string(i) + ": " + type_name(item.type) + " version " + std::to_string(item.version));
    }
    vlr.items.push_back(item);
  }

  // The items must be those of the point format, in order, then extra bytes.
  const auto expected = format_items(point_format);
  const ItemType extra = point_format >= 6 ? ItemType::Byte14 : ItemType::Byte;
  std::size_t i = 0;
  for (; i < expected.size(); ++i) {
    if (i >= vlr.items.size() || vlr.items[i].type != expected[i]) {
      fail(ErrorCode::Corrupted, name, std::string("point format ") + std::to_string(point_format) +
                                           " needs item " + std::to_string(i) + " to be " +
                                           type_name(expected[i]));
    }
    if (vlr.items[i].size != item_size(expected[i])) {
      fail(ErrorCode::Corrupted, name, std::string("item ") + type_name(expected[i]) + " of " +
                                           std::to_string(vlr.items[i].size) + " bytes");
    }
  }
  for (; i < vlr.items.size(); ++i) {
    if (vlr.items[i].type != extra || vlr.items[i].size == 0) {
      fail(ErrorCode::Corrupted, name, std::string("item ") + std::to_string(i) + ": " +
                                           type_name(vlr.items[i].type) + " of " +
                                           std::to_string(vlr.items[i].size) +
                                           " bytes where only extra bytes may follow");
    }
  }
  const bool layered_items = layered(vlr.items.front().type);
  if (layered_items != (vlr.compressor == LazCompressor::LayeredChunked)) {
    fail(ErrorCode::VersionUnsupported, name, std::string("compressor ") + std::to_string(compressor) +
                                                  " with point format " + std::to_string(point_format));
  }
  const std::size_t length = laz_record_length(vlr.items);
  if (length != record_length) {
    fail(ErrorCode::Corrupted, name, "items cover " + std::to_string(length) +
                                         " bytes of a " + std::to_string(record_length) + "-byte record");
  }
  return vlr;
}

std::vector<std::uint8_t> encode_laz_vlr(const LazVlr& vlr) {
  std::vector<std::uint8_t> out(kFixedPayload + kItemBytes * vlr.items.size());
  std::uint8_t* p = out.data();
  store_le<std::uint16_t>(p, static_cast<std::uint16_t>(vlr.compressor));
  store_le<std::uint16_t>(p + 2, vlr.coder);
  p[4] = vlr.version_major;
  p[5] = vlr.version_minor;
  store_le<std::uint16_t>(p + 6, vlr.version_revision);
  store_le<std::uint32_t>(p + 8, vlr.options);
  store_le<std::uint32_t>(p + 12, vlr.chunk_size);
  store_le<std::int64_t>(p + 16, vlr.special_evlr_count);
  store_le<std::int64_t>(p + 24, vlr.special_evlr_offset);
  store_le<std::uint16_t>(p + 32, static_cast<std::uint16_t>(vlr.items.size()));
  for (std::size_t i = 0; i < vlr.items.size(); ++i) {
    std::uint8_t* q = p + kFixedPayload + kItemBytes * i;
    store_le<std::uint16_t>(q, static_cast<std::uint16_t>(vlr.items[i].type));
    store_le<std::uint16_t>(q + 2, vlr.items[i].size);
    store_le<std::uint16_t>(q + 4, vlr.items[i].version);
  }
  return out;
}

LazVlr default_laz_vlr(std::uint8_t point_format, std::uint16_t record_length,
                       std::uint32_t chunk_size) {
  if (point_format > 10 || record_length < kStandardLength[point_format]) {
    throw Error(ErrorCode::InvalidArgument, "laz: no record layout for point format " +
                                                std::to_string(point_format) + " of " +
                                                std::to_string(record_length) + " bytes");
  }
  LazVlr vlr;
  const bool is_layered = point_format >= 6;
  vlr.compressor = is_layered ? LazCompressor::LayeredChunked : LazCompressor::PointwiseChunked;
  vlr.coder = 0;
  vlr.version_major = 3;
  vlr.version_minor = 4;
  vlr.version_revision = 0;
  vlr.options = 0;
  vlr.chunk_size = chunk_size;
  vlr.special_evlr_count = -1;
  vlr.special_evlr_offset = -1;
  const std::uint16_t version = is_layered ? 3 : 2;
  for (const ItemType type : format_items(point_format)) {
    vlr.items.push_back({type, item_size(type), type == ItemType::WavePacket13 ? std::uint16_t{1} : version});
  }
  const std::uint16_t extra = static_cast<std::uint16_t>(record_length - kStandardLength[point_format]);
  if (extra != 0) vlr.items.push_back({is_layered ? ItemType::Byte14 : ItemType::Byte, extra, version});
  return vlr;
}

}  // namespace sspc::io::laz
