// Rgb14 and RgbNir14 (item versions 3 and 4), both directions. A colour is
// coded byte by byte: a 7-bit mask of which bytes differ from the last
// colour (bit 6: the three channels differ from each other), then red's
// bytes as differences, green's and blue's as corrections of red's
// difference applied to their own last value. NIR is a layer of its own: a
// 2-bit mask and its two bytes' differences.
#include <cstring>

#include "io/byte_order.hpp"
#include "io/laz/layered_item_codecs.hpp"

namespace sspc::io::laz::layered {
namespace {

using Colour = std::array<std::uint16_t, 4>;

Colour load_colour(const std::uint8_t* p, bool nir) {
  Colour c{};
  for (std::size_t i = 0; i < (nir ? 4u : 3u); ++i) c[i] = load_le<std::uint16_t>(p + 2 * i);
  return c;
}

void store_colour(std::uint8_t* p, const Colour& c, bool nir) {
  for (std::size_t i = 0; i < (nir ? 4u : 3u); ++i) store_le<std::uint16_t>(p + 2 * i, c[i]);
}

std::int32_t clamp_u8(std::int32_t v) { return v < 0 ? 0 : (v > 255 ? 255 : v); }
std::uint32_t lo(std::uint16_t v) { return v & 0xFFu; }
std::uint32_t hi(std::uint16_t v) { return v >> 8; }

// The 7-bit mask of `c` against `last`.
std::uint32_t rgb_mask(const Colour& c, const Colour& last) {
  std::uint32_t sym = 0;
  for (std::uint32_t i = 0; i < 3; ++i) {
    if (lo(c[i]) != lo(last[i])) sym |= 1u << (2 * i);
    if (hi(c[i]) != hi(last[i])) sym |= 1u << (2 * i + 1);
  }
  if (lo(c[0]) != lo(c[1]) || lo(c[0]) != lo(c[2]) || hi(c[0]) != hi(c[1]) ||
      hi(c[0]) != hi(c[2])) {
    sym |= 1u << 6;
  }
  return sym;
}

// Decodes red, green and blue over `last` (the NIR entry is left alone).
void decode_rgb(ArithmeticDecoder& in, RgbChannel& m, Colour& last) {
  const std::uint32_t sym = in.decode_symbol(m.rgb_used);
  Colour c = last;
  std::uint32_t r_lo = lo(last[0]), r_hi = hi(last[0]);
  if (sym & 1) r_lo = (in.decode_symbol(m.rgb_diff[0]) + lo(last[0])) & 0xFF;
  if (sym & 2) r_hi = (in.decode_symbol(m.rgb_diff[1]) + hi(last[0])) & 0xFF;
  c[0] = static_cast<std::uint16_t>(r_lo | r_hi << 8);
  if (sym & (1u << 6)) {
    std::int32_t d = static_cast<std::int32_t>(r_lo) - static_cast<std::int32_t>(lo(last[0]));
    std::uint32_t g_lo = lo(last[1]), b_lo = lo(last[2]);
    if (sym & (1u << 2)) {
      g_lo = (in.decode_symbol(m.rgb_diff[2]) +
              static_cast<std::uint32_t>(clamp_u8(d + static_cast<std::int32_t>(lo(last[1]))))) &
             0xFF;
    }
    if (sym & (1u << 4)) {
      d = (d + static_cast<std::int32_t>(g_lo) - static_cast<std::int32_t>(lo(last[1]))) / 2;
      b_lo = (in.decode_symbol(m.rgb_diff[4]) +
              static_cast<std::uint32_t>(clamp_u8(d + static_cast<std::int32_t>(lo(last[2]))))) &
             0xFF;
    }
    d = static_cast<std::int32_t>(r_hi) - static_cast<std::int32_t>(hi(last[0]));
    std::uint32_t g_hi = hi(last[1]), b_hi = hi(last[2]);
    if (sym & (1u << 3)) {
      g_hi = (in.decode_symbol(m.rgb_diff[3]) +
              static_cast<std::uint32_t>(clamp_u8(d + static_cast<std::int32_t>(hi(last[1]))))) &
             0xFF;
    }
    if (sym & (1u << 5)) {
      d = (d + static_cast<std::int32_t>(g_hi) - static_cast<std::int32_t>(hi(last[1]))) / 2;
      b_hi = (in.decode_symbol(m.rgb_diff[5]) +
              static_cast<std::uint32_t>(clamp_u8(d + static_cast<std::int32_t>(hi(last[2]))))) &
             0xFF;
    }
    c[1] = static_cast<std::uint16_t>(g_lo | g_hi << 8);
    c[2] = static_cast<std::uint16_t>(b_lo | b_hi << 8);
  } else {
    c[1] = c[2] = c[0];
  }
  last[0] = c[0];
  last[1] = c[1];
  last[2] = c[2];
}

void encode_rgb(ArithmeticEncoder& out, RgbChannel& m, const Colour& c, const Colour& last,
                bool& changed) {
  const std::uint32_t sym = rgb_mask(c, last);
  out.encode_symbol(m.rgb_used, sym);
  const auto fold = [](std::int32_t v) { return static_cast<std::uint32_t>(v) & 0xFFu; };
  const auto i32 = [](std::uint32_t v) { return static_cast<std::int32_t>(v); };
  std::int32_t d_lo = 0, d_hi = 0;
  if (sym & 1) {
    d_lo = i32(lo(c[0])) - i32(lo(last[0]));
    out.encode_symbol(m.rgb_diff[0], fold(d_lo));
  }
  if (sym & 2) {
    d_hi = i32(hi(c[0])) - i32(hi(last[0]));
    out.encode_symbol(m.rgb_diff[1], fold(d_hi));
  }
  if (sym & (1u << 6)) {
    if (sym & (1u << 2)) {
      out.encode_symbol(m.rgb_diff[2], fold(i32(lo(c[1])) - clamp_u8(d_lo + i32(lo(last[1])))));
    }
    if (sym & (1u << 4)) {
      d_lo = (d_lo + i32(lo(c[1])) - i32(lo(last[1]))) / 2;
      out.encode_symbol(m.rgb_diff[4], fold(i32(lo(c[2])) - clamp_u8(d_lo + i32(lo(last[2])))));
    }
    if (sym & (1u << 3)) {
      out.encode_symbol(m.rgb_diff[3], fold(i32(hi(c[1])) - clamp_u8(d_hi + i32(hi(last[1])))));
    }
    if (sym & (1u << 5)) {
      d_hi = (d_hi + i32(hi(c[1])) - i32(hi(last[1]))) / 2;
      out.encode_symbol(m.rgb_diff[5], fold(i32(hi(c[2])) - clamp_u8(d_hi + i32(hi(last[2])))));
    }
  }
  if (sym != 0) changed = true;
}

void decode_nir(ArithmeticDecoder& in, RgbChannel& m, Colour& last) {
  const std::uint32_t sym = in.decode_symbol(m.nir_used);
  std::uint32_t n_lo = lo(last[3]), n_hi = hi(last[3]);
  if (sym & 1) n_lo = (in.decode_symbol(m.nir_diff[0]) + n_lo) & 0xFF;
  if (sym & 2) n_hi = (in.decode_symbol(m.nir_diff[1]) + n_hi) & 0xFF;
  last[3] = static_cast<std::uint16_t>(n_lo | n_hi << 8);
}

void encode_nir(ArithmeticEncoder& out, RgbChannel& m, std::uint16_t v, std::uint16_t last,
                bool& changed) {
  const std::uint32_t sym = (lo(v) != lo(last) ? 1u : 0u) | (hi(v) != hi(last) ? 2u : 0u);
  out.encode_symbol(m.nir_used, sym);
  if (sym & 1) out.encode_symbol(m.nir_diff[0], (lo(v) - lo(last)) & 0xFFu);
  if (sym & 2) out.encode_symbol(m.nir_diff[1], (hi(v) - hi(last)) & 0xFFu);
  if (sym != 0) changed = true;
}

}  // namespace

RgbChannel::RgbChannel(const std::array<std::uint16_t, 4>& seed)
    : last(seed),
      rgb_diff(6, ArithmeticSymbolModel(256)),
      nir_diff(2, ArithmeticSymbolModel(256)) {}

void RgbDecoder::start(const std::uint8_t* first, std::span<const Layer> layers,
                       std::uint32_t context) {
  rgb_ = open_layer(layers[0], selection_.rgb);
  if (nir_) nir_layer_ = open_layer(layers[1], selection_.nir);
  channels_.start(context, load_colour(first, nir_));
}

int RgbDecoder::overran_layer() const {
  if (rgb_ && rgb_->overran()) return 0;
  if (nir_layer_ && nir_layer_->overran()) return 1;
  return -1;
}

void RgbDecoder::decode(std::uint8_t* record, std::uint32_t context) {
  RgbChannel* models;
  RgbChannel* last;
  channels_.follow(context, models, last);
  if (rgb_) decode_rgb(*rgb_, *models, last->last);
  if (nir_layer_) decode_nir(*nir_layer_, *models, last->last);
  store_colour(record, last->last, nir_);
}

void RgbEncoder::start(const std::uint8_t* first, std::uint32_t context) {
  rgb_changed_ = nir_changed_ = false;
  channels_.start(context, load_colour(first, nir_));
}

void RgbEncoder::encode(const std::uint8_t* record, std::uint32_t context) {
  RgbChannel* models;
  RgbChannel* last;
  channels_.follow(context, models, last);
  const Colour c = load_colour(record, nir_);
  encode_rgb(rgb_, *models, c, last->last, rgb_changed_);
  if (nir_) encode_nir(nir_layer_, *models, c[3], last->last[3], nir_changed_);
  last->last = c;
}

void RgbEncoder::finish(std::vector<std::vector<std::uint8_t>>& layers) {
  std::vector<std::uint8_t> rgb = rgb_.finish();
  if (!rgb_changed_) rgb.clear();
  layers.push_back(std::move(rgb));
  if (nir_) {
    std::vector<std::uint8_t> nir = nir_layer_.finish();
    if (!nir_changed_) nir.clear();
    layers.push_back(std::move(nir));
  }
}

}  // namespace sspc::io::laz::layered
