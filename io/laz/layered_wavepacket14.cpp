// WavePacket14 (item versions 3 and 4), both directions: one layer. The
// descriptor index is a symbol; the offset is coded as "same", "after the
// last packet", a 32-bit difference (predicted by the last one) or raw;
// size, return point and dx, dy, dz as integers predicted by the last.
#include <cstring>

#include "io/byte_order.hpp"
#include "io/laz/layered_item_codecs.hpp"

namespace sspc::io::laz::layered {
namespace {

using Packet = std::array<std::uint8_t, kWavePacket14Size>;

struct WaveFields {
  std::uint64_t offset;
  std::uint32_t size;
  std::int32_t return_point, x, y, z;  // the f32 bits
};

WaveFields fields_of(const Packet& p) {
  return {load_le<std::uint64_t>(p.data() + 1), load_le<std::uint32_t>(p.data() + 9),
          load_le<std::int32_t>(p.data() + 13), load_le<std::int32_t>(p.data() + 17),
          load_le<std::int32_t>(p.data() + 21), load_le<std::int32_t>(p.data() + 25)};
}

void store_fields(Packet& p, const WaveFields& f) {
  store_le<std::uint64_t>(p.data() + 1, f.offset);
  store_le<std::uint32_t>(p.data() + 9, f.size);
  store_le<std::int32_t>(p.data() + 13, f.return_point);
  store_le<std::int32_t>(p.data() + 17, f.x);
  store_le<std::int32_t>(p.data() + 21, f.y);
  store_le<std::int32_t>(p.data() + 25, f.z);
}

Packet packet_at(const std::uint8_t* p) {
  Packet out;
  std::memcpy(out.data(), p, out.size());
  return out;
}

}  // namespace

void WaveDecoder::start(const std::uint8_t* first, Layer layer, std::uint32_t context) {
  layer_ = open_layer(layer, selection_.wave_packet);
  channels_.start(context, packet_at(first));
}

void WaveDecoder::decode(std::uint8_t* record, std::uint32_t context) {
  WaveChannel* m;
  WaveChannel* last;
  channels_.follow(context, m, last);
  if (layer_) {
    ArithmeticDecoder& in = *layer_;
    Packet p{};
    p[0] = static_cast<std::uint8_t>(in.decode_symbol(m->packet_index));
    const WaveFields before = fields_of(last->last);
    WaveFields f{};
    m->last_offset_symbol = in.decode_symbol(m->offset_diff[m->last_offset_symbol]);
    switch (m->last_offset_symbol) {
      case 0:
        f.offset = before.offset;
        break;
      case 1:
        f.offset = before.offset + before.size;
        break;
      case 2:
        m->last_offset_diff = m->offset.decode(in, m->last_offset_diff, 0);
        f.offset = before.offset +
                   static_cast<std::uint64_t>(static_cast<std::int64_t>(m->last_offset_diff));
        break;
      default:
        f.offset = in.read_int64();
        break;
    }
    f.size = static_cast<std::uint32_t>(
        m->packet_size.decode(in, static_cast<std::int32_t>(before.size), 0));
    f.return_point = m->return_point.decode(in, before.return_point, 0);
    f.x = m->xyz.decode(in, before.x, 0);
    f.y = m->xyz.decode(in, before.y, 1);
    f.z = m->xyz.decode(in, before.z, 2);
    store_fields(p, f);
    last->last = p;
  }
  std::memcpy(record, last->last.data(), kWavePacket14Size);
}

void WaveEncoder::start(const std::uint8_t* first, std::uint32_t context) {
  changed_ = false;
  channels_.start(context, packet_at(first));
}

void WaveEncoder::encode(const std::uint8_t* record, std::uint32_t context) {
  WaveChannel* m;
  WaveChannel* last;
  channels_.follow(context, m, last);
  const Packet p = packet_at(record);
  if (p != last->last) changed_ = true;
  layer_.encode_symbol(m->packet_index, p[0]);
  const WaveFields f = fields_of(p);
  const WaveFields before = fields_of(last->last);
  const auto diff64 = static_cast<std::int64_t>(f.offset - before.offset);
  const auto diff32 = static_cast<std::int32_t>(diff64);
  std::uint32_t symbol;
  if (diff64 != diff32) {
    symbol = 3;
  } else if (diff32 == 0) {
    symbol = 0;
  } else if (diff64 == static_cast<std::int64_t>(before.size)) {
    // LASzip compares against the size as an i32; as u32 here, which is
    // what its decoder adds (the same for every size below 2^31).
    symbol = 1;
  } else {
    symbol = 2;
  }
  layer_.encode_symbol(m->offset_diff[m->last_offset_symbol], symbol);
  m->last_offset_symbol = symbol;
  if (symbol == 2) {
    m->offset.encode(layer_, m->last_offset_diff, diff32, 0);
    m->last_offset_diff = diff32;
  } else if (symbol == 3) {
    layer_.write_int64(f.offset);
  }
  m->packet_size.encode(layer_, static_cast<std::int32_t>(before.size),
                        static_cast<std::int32_t>(f.size), 0);
  m->return_point.encode(layer_, before.return_point, f.return_point, 0);
  m->xyz.encode(layer_, before.x, f.x, 0);
  m->xyz.encode(layer_, before.y, f.y, 1);
  m->xyz.encode(layer_, before.z, f.z, 2);
  last->last = p;
}

void WaveEncoder::finish(std::vector<std::vector<std::uint8_t>>& layers) {
  std::vector<std::uint8_t> bytes = layer_.finish();
  if (!changed_) bytes.clear();
  layers.push_back(std::move(bytes));
}

}  // namespace sspc::io::laz::layered
