#include "io/laz/laz_pointwise_chunk.hpp"

#include <algorithm>
#include <cstring>
#include <memory>
#include <optional>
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

struct PointwiseChunkDecoder::Slot : ItemSlot {};

PointwiseChunkDecoder::PointwiseChunkDecoder(const std::vector<LazItem>& items)
    : record_length_(laz_record_length(items)) {
  for (auto& s : make_slots(items)) slots_.push_back(Slot{std::move(s)});
}

PointwiseChunkDecoder::~PointwiseChunkDecoder() = default;
PointwiseChunkDecoder::PointwiseChunkDecoder(PointwiseChunkDecoder&&) noexcept = default;
PointwiseChunkDecoder& PointwiseChunkDecoder::operator=(PointwiseChunkDecoder&&) noexcept = default;

std::size_t PointwiseChunkDecoder::decode(std::span<const std::uint8_t> chunk, std::size_t point_count,
                                          std::span<std::uint8_t> records, const ChunkContext& where,
                                          ChunkEnd end) {
  if (point_count == 0) return 0;
  const std::size_t length = record_length_;
  if (records.size() / length < point_count) {
    throw Error(ErrorCode::Internal, where.describe() + ": record buffer too small");
  }
  if (chunk.size() < length) {
    throw Error(ErrorCode::Truncated, where.describe() + ": the first record needs " +
                                          std::to_string(length) + " bytes, the chunk has " +
                                          std::to_string(chunk.size()));
  }
  std::uint8_t* out = records.data();
  std::memcpy(out, chunk.data(), length);
  for (auto& s : slots_) s.codec->init(out + s.offset);
  const auto stream = chunk.subspan(length);
  // A one-point chunk's stream is only the coder's closing bytes (the 4
  // its decoder would read first), which nothing needs to decode.
  if (point_count == 1) {
    return end == ChunkEnd::Exact ? chunk.size() : length + std::min<std::size_t>(4, stream.size());
  }
  ArithmeticDecoder in(stream);
  for (std::size_t i = 1; i < point_count; ++i) {
    std::uint8_t* record = out + i * length;
    for (auto& s : slots_) s.codec->decode(in, record + s.offset);
    // A stream past its bytes decodes zeros; stop soon rather than
    // spending a whole chunk of work on garbage.
    if ((i & 1023) == 0 && in.overran()) break;
  }
  if (in.overran()) {
    throw Error(ErrorCode::Corrupted, where.describe() + ": the coded points run past the chunk's " +
                                          std::to_string(chunk.size()) + " bytes");
  }
  if (end == ChunkEnd::Exact && in.position() != stream.size()) {
    throw Error(ErrorCode::Corrupted, where.describe() + ": the coded points end at byte " +
                                          std::to_string(length + in.position()) + " of the chunk's " +
                                          std::to_string(chunk.size()));
  }
  return length + in.position();
}

void decode_pointwise_chunk(const std::vector<LazItem>& items, std::span<const std::uint8_t> chunk,
                            std::size_t point_count, std::span<std::uint8_t> records,
                            const ChunkContext& where, bool exact_end) {
  if (point_count == 0) return;
  std::optional<PointwiseChunkDecoder> decoder;
  try {
    decoder.emplace(items);
  } catch (const Error& e) {
    throw Error(e.code(), where.describe() + ": " + e.what());
  }
  decoder->decode(chunk, point_count, records, where, exact_end ? ChunkEnd::Exact : ChunkEnd::Open);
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
