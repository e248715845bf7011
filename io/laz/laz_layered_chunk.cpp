// The chunk layout of layered LAZ (see laz_layered_chunk.hpp): the raw
// first point, the point count, every layer's byte count, the layers; and
// the one order in which the items code a record, written once per
// direction.
#include "io/laz/laz_layered_chunk.hpp"

#include <cstring>
#include <optional>
#include <string>

#include "error/error.hpp"
#include "io/byte_cursor.hpp"  // ByteAppender (header only)
#include "io/byte_order.hpp"
#include "io/laz/layered_item_codecs.hpp"

namespace sspc::io::laz {
namespace {

using layered::Layer;

const char* const kPoint14LayerNames[layered::kPoint14Layers] = {
    "channel/returns/xy", "z",         "classification", "flags",   "intensity",
    "scan angle",         "user data", "point source",   "GPS time"};

// The item list of a layered record, checked: Point14, then at most one of
// Rgb14 / RgbNir14, at most one WavePacket14, at most one Byte14, in this
// order, each of version 3 or 4.
struct LayeredPlan {
  std::uint16_t point_version = 3;
  bool rgb = false, nir = false;
  std::uint16_t rgb_version = 3;
  bool wave = false;
  std::uint16_t wave_version = 3;
  std::size_t extra_bytes = 0;
  std::uint16_t byte_version = 3;
  std::size_t record_size = 0;
  std::size_t layer_count = 0;
};

std::string item_name(const LazItem& item) {
  return "item type " + std::to_string(static_cast<unsigned>(item.type)) + " (size " +
         std::to_string(item.size) + ", version " + std::to_string(item.version) + ")";
}

[[noreturn]] void refuse(ErrorCode code, const std::string& what) {
  throw Error(code, "laz layered record: " + what);
}

LayeredPlan plan_items(const std::vector<LazItem>& items, ErrorCode bad) {
  if (items.empty() || items[0].type != ItemType::Point14) {
    refuse(bad, "the first item must be Point14");
  }
  LayeredPlan plan;
  std::size_t stage = 0;  // 1 after Point14, 2 after a colour, 3 after a wave packet, 4 after bytes
  for (const LazItem& item : items) {
    if (item.version < 2 || item.version > 4) {
      refuse(ErrorCode::VersionUnsupported,
             item_name(item) + ": only versions 3 and 4 are layered");
    }
    // Some writers label version 3 as 2; LASzip reads it as 3.
    const std::uint16_t version = item.version == 2 ? 3 : item.version;
    switch (item.type) {
      case ItemType::Point14:
        if (stage != 0 || item.size != layered::kPoint14Size)
          refuse(bad, item_name(item) + " out of place or size");
        plan.point_version = version;
        stage = 1;
        plan.layer_count += layered::kPoint14Layers;
        break;
      case ItemType::Rgb14:
      case ItemType::RgbNir14: {
        const bool nir = item.type == ItemType::RgbNir14;
        if (stage != 1 || item.size != (nir ? layered::kRgbNir14Size : layered::kRgb14Size)) {
          refuse(bad, item_name(item) + " out of place or size");
        }
        plan.rgb = true;
        plan.nir = nir;
        plan.rgb_version = version;
        stage = 2;
        plan.layer_count += nir ? 2 : 1;
        break;
      }
      case ItemType::WavePacket14:
        if (stage < 1 || stage > 2 || item.size != layered::kWavePacket14Size)
          refuse(bad, item_name(item) + " out of place or size");
        plan.wave = true;
        plan.wave_version = version;
        stage = 3;
        plan.layer_count += 1;
        break;
      case ItemType::Byte14:
        if (stage < 1 || stage > 3 || item.size == 0)
          refuse(bad, item_name(item) + " out of place or size");
        plan.extra_bytes = item.size;
        plan.byte_version = version;
        stage = 4;
        plan.layer_count += item.size;
        break;
      default:
        refuse(ErrorCode::VersionUnsupported, item_name(item) + " is not a layered item");
    }
    plan.record_size += item.size;
  }
  return plan;
}

// The items of one chunk in one direction.
template <class PointCoder, class RgbCoder, class WaveCoder, class ByteCoder>
struct ItemCoders {
  PointCoder point;
  std::optional<RgbCoder> rgb;
  std::optional<WaveCoder> wave;
  std::optional<ByteCoder> bytes;
};

}  // namespace

std::uint64_t layered_chunk_extent(const std::vector<LazItem>& items, std::span<const std::uint8_t> bytes,
                                   std::size_t point_count, const ChunkContext& where) {
  LayeredPlan plan;
  try {
    plan = plan_items(items, ErrorCode::Corrupted);
  } catch (const Error& e) {
    throw Error(e.code(), where.describe() + ": " + e.what());
  }
  const std::uint64_t rs = plan.record_size;
  const auto truncated = [&](const char* what) {
    throw Error(ErrorCode::Truncated, where.describe() + ": the data ends inside " + std::string(what));
  };
  if (bytes.size() < rs) truncated("the first point");
  const std::uint64_t head = rs + 4 + 4 * static_cast<std::uint64_t>(plan.layer_count);
  // A chunk of one point may end with it (see decode_layered_chunk).
  const bool counted = bytes.size() >= rs + 4 && load_le<std::uint32_t>(bytes.data() + rs) == point_count;
  if (point_count == 1 && !counted) return rs;
  if (bytes.size() < head) truncated("the chunk head");
  const auto count = load_le<std::uint32_t>(bytes.data() + rs);
  if (count != point_count) {
    throw Error(ErrorCode::Corrupted, where.describe() + ": the chunk holds " + std::to_string(count) +
                                          " points, chunks of this file hold " + std::to_string(point_count));
  }
  std::uint64_t total = head;
  for (std::size_t i = 0; i < plan.layer_count; ++i) total += load_le<std::uint32_t>(bytes.data() + rs + 4 + 4 * i);
  return total;
}

void decode_layered_chunk(const std::vector<LazItem>& items, std::span<const std::uint8_t> chunk,
                          std::size_t point_count, std::span<std::uint8_t> records,
                          const ChunkContext& where) {
  decode_layered_chunk(items, chunk, point_count, records, where, LayeredSelection{});
}

void decode_layered_chunk(const std::vector<LazItem>& items, std::span<const std::uint8_t> chunk,
                          std::size_t point_count, std::span<std::uint8_t> records,
                          const ChunkContext& where, const LayeredSelection& selection) {
  LayeredPlan plan;
  try {
    plan = plan_items(items, ErrorCode::Corrupted);
  } catch (const Error& e) {
    throw Error(e.code(), where.describe() + ": " + e.what());
  }
  const std::size_t rs = plan.record_size;
  if (point_count > records.size() / rs || records.size() != point_count * rs) {
    throw Error(ErrorCode::InvalidArgument,
                where.describe() + ": " + std::to_string(records.size()) + " bytes for " +
                    std::to_string(point_count) + " records of " + std::to_string(rs));
  }
  if (point_count == 0) return;

  // Chunk offsets in messages are file offsets.
  const auto at = [&](std::size_t position) {
    return where.describe() + ": byte offset " + std::to_string(where.offset + position) + ": ";
  };
  const auto need = [&](std::size_t position, std::uint64_t n, const char* what) {
    if (n > chunk.size() - position) {
      throw Error(ErrorCode::Truncated, at(position) + what + " needs " + std::to_string(n) +
                                            " bytes, only " +
                                            std::to_string(chunk.size() - position) + " present");
    }
  };
  std::size_t pos = 0;
  need(pos, rs, "the first point");
  std::memcpy(records.data(), chunk.data(), rs);
  pos += rs;
  // A chunk of one point may end with it: nothing else is needed.
  if (point_count == 1 && pos == chunk.size()) return;

  need(pos, 4, "the chunk point count");
  const auto count = load_le<std::uint32_t>(chunk.data() + pos);
  if (count != point_count) {
    throw Error(ErrorCode::Corrupted, at(pos) + "the chunk holds " + std::to_string(count) +
                                          " points, the chunk table says " +
                                          std::to_string(point_count));
  }
  pos += 4;
  need(pos, 4 * static_cast<std::uint64_t>(plan.layer_count), "the layer byte counts");
  const std::uint8_t* sizes = chunk.data() + pos;
  pos += 4 * plan.layer_count;
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < plan.layer_count; ++i) total += load_le<std::uint32_t>(sizes + 4 * i);
  need(pos, total, "the layers");
  if (total < chunk.size() - pos) {
    throw Error(ErrorCode::Corrupted,
                at(pos) + std::to_string(chunk.size() - pos - total) + " bytes follow the layers");
  }
  std::vector<Layer> layers(plan.layer_count);
  for (std::size_t i = 0; i < plan.layer_count; ++i) {
    const std::uint32_t n = load_le<std::uint32_t>(sizes + 4 * i);
    layers[i] = chunk.subspan(pos, n);
    pos += n;
  }

  ItemCoders<layered::Point14Decoder, layered::RgbDecoder, layered::WaveDecoder,
             layered::ByteDecoder>
      coders{layered::Point14Decoder(plan.point_version, selection), std::nullopt, std::nullopt,
             std::nullopt};
  std::span<const Layer> rest(layers);
  std::uint32_t context = 0;
  const std::uint8_t* first = records.data();
  coders.point.start(first, rest.first<layered::kPoint14Layers>(), context);
  rest = rest.subspan(layered::kPoint14Layers);
  std::size_t offset = layered::kPoint14Size;
  const std::size_t rgb_offset = offset;
  if (plan.rgb) {
    coders.rgb.emplace(plan.rgb_version, plan.nir, selection);
    coders.rgb->start(first + offset, rest, context);
    rest = rest.subspan(coders.rgb->layer_count());
    offset += plan.nir ? layered::kRgbNir14Size : layered::kRgb14Size;
  }
  const std::size_t wave_offset = offset;
  if (plan.wave) {
    coders.wave.emplace(plan.wave_version, selection);
    coders.wave->start(first + offset, rest[0], context);
    rest = rest.subspan(1);
    offset += layered::kWavePacket14Size;
  }
  const std::size_t byte_offset = offset;
  if (plan.extra_bytes != 0) {
    coders.bytes.emplace(plan.byte_version, plan.extra_bytes, selection);
    coders.bytes->start(first + offset, rest, context);
  }

  // A valid layer holds every byte its decoder reads; reading past it
  // means the layer sizes or the layer bytes are wrong.
  const auto overran = [&](int layer, const std::string& name) {
    throw Error(ErrorCode::Corrupted, where.describe() + ": the " + name + " layer (" +
                                          std::to_string(layer) +
                                          ") ends before the chunk's last point");
  };
  std::size_t i = 1;
  try {
    std::uint8_t* record = records.data() + rs;
    for (; i < point_count; ++i, record += rs) {
      context = 0;  // Point14 sets it (version 3: only on a change of channel)
      coders.point.decode(record, context);
      if (coders.rgb) coders.rgb->decode(record + rgb_offset, context);
      if (coders.wave) coders.wave->decode(record + wave_offset, context);
      if (coders.bytes) coders.bytes->decode(record + byte_offset, context);
      // A chunk table may claim far more points than the layers hold:
      // stop soon after the channel layer runs dry, not at the end.
      if ((i & 4095) == 0 && coders.point.overran_layer() == 0) break;
    }
  } catch (const Error& e) {
    throw Error(e.code(), where.describe() + ": point " + std::to_string(i) + ": " + e.what());
  }
  if (const int l = coders.point.overran_layer(); l >= 0) overran(l, kPoint14LayerNames[l]);
  if (coders.rgb) {
    if (const int l = coders.rgb->overran_layer(); l >= 0) overran(l, l == 0 ? "rgb" : "nir");
  }
  if (coders.wave && coders.wave->overran()) overran(0, "wave packet");
  if (coders.bytes) {
    if (const int l = coders.bytes->overran_layer(); l >= 0) {
      overran(l, "extra byte " + std::to_string(l));
    }
  }
}

std::vector<std::uint8_t> encode_layered_chunk(const std::vector<LazItem>& items,
                                               std::span<const std::uint8_t> records,
                                               std::size_t point_count) {
  const LayeredPlan plan = plan_items(items, ErrorCode::InvalidArgument);
  const std::size_t rs = plan.record_size;
  if (point_count > records.size() / rs || records.size() != point_count * rs ||
      point_count > 0xFFFFFFFFu) {
    throw Error(ErrorCode::InvalidArgument, "laz layered chunk: " + std::to_string(records.size()) +
                                                " bytes for " + std::to_string(point_count) +
                                                " records of " + std::to_string(rs));
  }
  ByteAppender out;
  if (point_count == 0) return std::move(out.bytes());

  ItemCoders<layered::Point14Encoder, layered::RgbEncoder, layered::WaveEncoder,
             layered::ByteEncoder>
      coders{layered::Point14Encoder(plan.point_version), std::nullopt, std::nullopt, std::nullopt};
  std::uint32_t context = 0;
  const std::uint8_t* first = records.data();
  out.append(records.first(rs));
  coders.point.start(first, context);
  std::size_t offset = layered::kPoint14Size;
  const std::size_t rgb_offset = offset;
  if (plan.rgb) {
    coders.rgb.emplace(plan.rgb_version, plan.nir);
    coders.rgb->start(first + offset, context);
    offset += plan.nir ? layered::kRgbNir14Size : layered::kRgb14Size;
  }
  const std::size_t wave_offset = offset;
  if (plan.wave) {
    coders.wave.emplace(plan.wave_version);
    coders.wave->start(first + offset, context);
    offset += layered::kWavePacket14Size;
  }
  const std::size_t byte_offset = offset;
  if (plan.extra_bytes != 0) {
    coders.bytes.emplace(plan.byte_version, plan.extra_bytes);
    coders.bytes->start(first + offset, context);
  }

  const std::uint8_t* record = records.data() + rs;
  for (std::size_t i = 1; i < point_count; ++i, record += rs) {
    context = 0;
    coders.point.encode(record, context);
    if (coders.rgb) coders.rgb->encode(record + rgb_offset, context);
    if (coders.wave) coders.wave->encode(record + wave_offset, context);
    if (coders.bytes) coders.bytes->encode(record + byte_offset, context);
  }

  std::vector<std::vector<std::uint8_t>> layers;
  layers.reserve(plan.layer_count);
  coders.point.finish(layers);
  if (coders.rgb) coders.rgb->finish(layers);
  if (coders.wave) coders.wave->finish(layers);
  if (coders.bytes) coders.bytes->finish(layers);
  out.put<std::uint32_t>(static_cast<std::uint32_t>(point_count));
  for (const auto& layer : layers) {
    if (layer.size() > 0xFFFFFFFFu) {
      throw Error(ErrorCode::LimitExceeded, "laz layered chunk: a layer of more than 4 GiB");
    }
    out.put<std::uint32_t>(static_cast<std::uint32_t>(layer.size()));
  }
  for (const auto& layer : layers) out.append(layer);
  return std::move(out.bytes());
}

}  // namespace sspc::io::laz
