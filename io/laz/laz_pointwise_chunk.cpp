#include "io/laz/laz_pointwise_chunk.hpp"

#include <cstring>
#include <memory>
#include <string>

#include "error/error.hpp"
#include "io/laz/laz_arithmetic_coder.hpp"
#include "io/laz/laz_pointwise_items.hpp"
#include "io/laz/laz_vlr.hpp"

namespace sspc::io::laz {

std::unique_ptr<PointwiseItemCodec> make_pointwise_codec(const LazItem& item) {
  const auto v = item.version;
  switch (item.type) {
    case ItemType::Point10:
      if (v == 1) return make_point10_v1();
      if (v == 2) return make_point10_v2();
      break;
    case ItemType::GpsTime11:
      if (v == 1) return make_gpstime11_v1();
      if (v == 2) return make_gpstime11_v2();
      break;
    case ItemType::Rgb12:
      if (v == 1) return make_rgb12_v1();
      if (v == 2) return make_rgb12_v2();
      break;
    case ItemType::Byte:
      if (item.size == 0) break;
      if (v == 1) return make_byte_v1(item.size);
      if (v == 2) return make_byte_v2(item.size);
      break;
    case ItemType::WavePacket13:
      if (v == 1) return make_wavepacket13_v1();
      break;
    default:
      break;
  }
  throw Error(ErrorCode::VersionUnsupported,
              "laz: no pointwise codec for item type " + std::to_string(static_cast<int>(item.type)) +
                  " version " + std::to_string(v));
}

namespace {

struct ItemSlot {
  std::unique_ptr<PointwiseItemCodec> codec;
  std::size_t offset = 0;
};

std::vector<ItemSlot> make_slots(const std::vector<LazItem>& items) {
  std::vector<ItemSlot> slots;
  std::size_t offset = 0;
  for (const auto& item : items) {
    slots.push_back({make_pointwise_codec(item), offset});
    offset += item.size;
  }
  return slots;
}

}  // namespace

void decode_pointwise_chunk(const std::vector<LazItem>& items, std::span<const std::uint8_t> chunk,
                            std::size_t point_count, std::span<std::uint8_t> records,
                            const ChunkContext& where, bool exact_end) {
  if (point_count == 0) return;
  const std::size_t length = laz_record_length(items);
  if (records.size() / length < point_count) {
    throw Error(ErrorCode::Internal, where.describe() + ": record buffer too small");
  }
  if (chunk.size() < length) {
    throw Error(ErrorCode::Truncated, where.describe() + ": the first record needs " +
                                          std::to_string(length) + " bytes, the chunk has " +
                                          std::to_string(chunk.size()));
  }
  std::vector<ItemSlot> slots;
  try {
    slots = make_slots(items);
  } catch (const Error& e) {
    throw Error(e.code(), where.describe() + ": " + e.what());
  }
  std::uint8_t* out = records.data();
  std::memcpy(out, chunk.data(), length);
  for (auto& s : slots) s.codec->init(out + s.offset);
  if (point_count == 1) return;  // LASzip's stream tail is then not needed
  const auto stream = chunk.subspan(length);
  ArithmeticDecoder in(stream);
  for (std::size_t i = 1; i < point_count; ++i) {
    std::uint8_t* record = out + i * length;
    for (auto& s : slots) s.codec->decode(in, record + s.offset);
    // A stream past its bytes decodes zeros; stop soon rather than
    // spending a whole chunk of work on garbage.
    if ((i & 1023) == 0 && in.overran()) break;
  }
  if (in.overran()) {
    throw Error(ErrorCode::Corrupted, where.describe() + ": the coded points run past the chunk's " +
                                          std::to_string(chunk.size()) + " bytes");
  }
  if (exact_end && in.position() != stream.size()) {
    throw Error(ErrorCode::Corrupted, where.describe() + ": the coded points end at byte " +
                                          std::to_string(length + in.position()) + " of the chunk's " +
                                          std::to_string(chunk.size()));
  }
}

std::vector<std::uint8_t> encode_pointwise_chunk(const std::vector<LazItem>& items,
                                                 std::span<const std::uint8_t> records,
                                                 std::size_t point_count) {
  const std::size_t length = laz_record_length(items);
  if (point_count == 0) return {};
  if (records.size() / length < point_count) {
    throw Error(ErrorCode::Internal, "laz: fewer record bytes than points to encode");
  }
  auto slots = make_slots(items);
  const std::uint8_t* in = records.data();
  for (auto& s : slots) s.codec->init(in + s.offset);
  ArithmeticEncoder out;
  for (std::size_t i = 1; i < point_count; ++i) {
    const std::uint8_t* record = in + i * length;
    for (auto& s : slots) s.codec->encode(out, record + s.offset);
  }
  auto stream = out.finish();
  std::vector<std::uint8_t> chunk(length + stream.size());
  std::memcpy(chunk.data(), in, length);
  std::memcpy(chunk.data() + length, stream.data(), stream.size());
  return chunk;
}

}  // namespace sspc::io::laz
