// Point14 (item versions 3 and 4), decoding: the mirror of
// layered_point14_encoder.cpp, step for step.
#include <string>

#include "error/error.hpp"
#include "io/laz/layered_item_codecs.hpp"

namespace sspc::io::laz::layered {
namespace {

// Wrapping arithmetic of the format (32-bit two's complement), without
// signed overflow.
std::int32_t wrap_add(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}
std::int32_t wrap_mul(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) * static_cast<std::uint32_t>(b));
}

}  // namespace

void Point14Decoder::start(const std::uint8_t* first, std::span<const Layer, kPoint14Layers> layers,
                           std::uint32_t& context) {
  const std::array<bool, kPoint14Layers> wanted{true,
                                                selection_.z,
                                                selection_.classification,
                                                selection_.flags,
                                                selection_.intensity,
                                                selection_.scan_angle,
                                                selection_.user_data,
                                                selection_.point_source,
                                                selection_.gps_time};
  for (std::size_t i = 0; i < kPoint14Layers; ++i) layers_[i] = open_layer(layers[i], wanted[i]);
  // The channel layer is needed by every point after the first; an empty
  // one decodes as zeros and is reported as overrun.
  if (!layers_[kXy]) layers_[kXy].emplace(layers[kXy]);
  Point14 seed;
  seed.load(first);
  for (auto& c : channels_) c.reset();
  current_ = seed.scanner_channel;
  channels_[current_] = std::make_unique<Point14Channel>(seed);
  context = current_;
}

int Point14Decoder::overran_layer() const {
  for (std::size_t i = 0; i < kPoint14Layers; ++i) {
    if (layers_[i] && layers_[i]->overran()) return static_cast<int>(i);
  }
  return -1;
}

void Point14Decoder::decode(std::uint8_t* record, std::uint32_t& context) {
  ArithmeticDecoder& xy = *layers_[kXy];
  Point14Channel* ch = channels_[current_].get();

  // Which fields changed, in the context of how the channel's last point
  // returned: first (1), last (2), GPS time changed (4).
  std::uint32_t changed;
  {
    const Point14& p = ch->last;
    const std::uint32_t lpr = (p.return_number == 1 ? 1u : 0u) |
                              (p.return_number >= p.number_of_returns ? 2u : 0u) |
                              (p.gps_time_change ? 4u : 0u);
    changed = xy.decode_symbol(ch->changed_values[lpr]);
    if (changed & (1u << 6)) {
      const std::uint32_t step = xy.decode_symbol(ch->scanner_channel);
      const std::uint32_t channel = (current_ + step + 1) % kChannels;
      if (!channels_[channel]) channels_[channel] = std::make_unique<Point14Channel>(ch->last);
      current_ = channel;
      context = channel;
      ch = channels_[channel].get();
      ch->last.scanner_channel = static_cast<std::uint8_t>(channel);
    }
    if (version_ >= 4) context = current_;
  }
  Point14& last = ch->last;
  const bool point_source_change = (changed & (1u << 5)) != 0;
  const bool gps_time_change = (changed & (1u << 4)) != 0;
  const bool scan_angle_change = (changed & (1u << 3)) != 0;

  std::uint32_t n = last.number_of_returns;
  std::uint32_t r = last.return_number;
  if (changed & (1u << 2)) {
    n = xy.decode_symbol(ch->number_of_returns[n]);
    last.number_of_returns = static_cast<std::uint8_t>(n);
  }
  switch (changed & 3u) {
    case 0:
      break;
    case 1:
      r = (r + 1) & 15;
      break;
    case 2:
      r = (r + 15) & 15;
      break;
    default:
      if (gps_time_change) {
        r = xy.decode_symbol(ch->return_number[r]);
      } else {
        r = (r + xy.decode_symbol(ch->return_number_gps_same) + 2) & 15;
      }
      break;
  }
  last.return_number = static_cast<std::uint8_t>(r);

  const std::uint32_t m = return_map_6(n, r);
  const std::uint32_t l = return_level_8(n, r);
  // first (2) / last (1) return of the current point
  const std::uint32_t cpr = (r == 1 ? 2u : 0u) | (r >= n ? 1u : 0u);
  const std::uint32_t single = n == 1 ? 1u : 0u;

  const std::uint32_t xy_ctx = (m << 1) | (gps_time_change ? 1u : 0u);
  {
    StreamingMedian5& mx = ch->x_median[xy_ctx];
    const std::int32_t dx = ch->dx.decode(xy, mx.get(), single);
    last.x = wrap_add(last.x, dx);
    mx.add(dx);
    StreamingMedian5& my = ch->y_median[xy_ctx];
    const std::int32_t dy = ch->dy.decode(xy, my.get(), single + k_context(ch->dx.k(), 20));
    last.y = wrap_add(last.y, dy);
    my.add(dy);
  }

  if (layers_[kZ]) {
    const std::uint32_t k = (ch->dx.k() + ch->dy.k()) / 2;
    last.z = ch->z.decode(*layers_[kZ], ch->last_z[l], single + k_context(k, 18));
    ch->last_z[l] = last.z;
  }

  if (layers_[kClassification]) {
    const std::uint32_t ctx = ((last.classification & 0x1Fu) << 1) + (cpr == 3 ? 1u : 0u);
    last.classification = static_cast<std::uint8_t>(
        layers_[kClassification]->decode_symbol(ch->classification[ctx]));
  }

  if (layers_[kFlags]) {
    const std::uint32_t f =
        layers_[kFlags]->decode_symbol(ch->flags[last.coded_flags()]);
    last.edge_of_flight_line = static_cast<std::uint8_t>((f >> 5) & 1);
    last.scan_direction = static_cast<std::uint8_t>((f >> 4) & 1);
    last.classification_flags = static_cast<std::uint8_t>(f & 0x0F);
  }

  if (layers_[kIntensity]) {
    const std::uint32_t ctx = (cpr << 1) | (gps_time_change ? 1u : 0u);
    const auto value = static_cast<std::uint16_t>(
        ch->intensity.decode(*layers_[kIntensity], ch->last_intensity[ctx], cpr));
    ch->last_intensity[ctx] = value;
    last.intensity = value;
  }

  if (layers_[kScanAngle] && scan_angle_change) {
    last.scan_angle = static_cast<std::int16_t>(
        ch->scan_angle.decode(*layers_[kScanAngle], last.scan_angle, gps_time_change ? 1 : 0));
  }

  if (layers_[kUserData]) {
    last.user_data = static_cast<std::uint8_t>(
        layers_[kUserData]->decode_symbol(ch->user_data[last.user_data / 4]));
  }

  if (layers_[kPointSource] && point_source_change) {
    last.point_source = static_cast<std::uint16_t>(
        ch->point_source.decode(*layers_[kPointSource], last.point_source, 0));
  }

  if (layers_[kGpsTime] && gps_time_change) {
    decode_gps_time(*ch);
    last.gps_time = ch->gps_sequences.time[ch->gps_sequences.last];
  }

  last.store(record);
  last.gps_time_change = gps_time_change;
}

void Point14Decoder::decode_gps_time(Point14Channel& ch) {
  ArithmeticDecoder& in = *layers_[kGpsTime];
  GpsSequences& s = ch.gps_sequences;
  // A valid stream switches sequence at most once per point (the encoder
  // only switches to a sequence the time fits); a second switch is garbage,
  // and would otherwise let a corrupt stream loop.
  for (int switches = 0;; ++switches) {
    if (switches > 1) {
      throw Error(ErrorCode::Corrupted, "GPS time layer switches sequence twice for one point");
    }
    const std::uint32_t q = s.last;
    if (s.diff[q] == 0) {
      const std::uint32_t multi = in.decode_symbol(ch.gps_zero_diff);
      if (multi == 0) {
        s.diff[q] = ch.gps.decode(in, 0, 0);
        s.time[q] += static_cast<std::uint64_t>(static_cast<std::int64_t>(s.diff[q]));
        s.extreme_count[q] = 0;
      } else if (multi == 1) {
        s.next = (s.next + 1) & 3;
        const auto high = static_cast<std::uint32_t>(
            ch.gps.decode(in, static_cast<std::int32_t>(s.time[q] >> 32), 8));
        s.time[s.next] = static_cast<std::uint64_t>(high) << 32 | in.read_int();
        s.last = s.next;
        s.diff[s.last] = 0;
        s.extreme_count[s.last] = 0;
      } else {
        s.last = (q + multi - 1) & 3;
        continue;
      }
      return;
    }
    const std::uint32_t multi = in.decode_symbol(ch.gps_multi);
    if (multi == 1) {
      s.time[q] +=
          static_cast<std::uint64_t>(static_cast<std::int64_t>(ch.gps.decode(in, s.diff[q], 1)));
      s.extreme_count[q] = 0;
    } else if (multi < kGpsMultiCodeFull) {
      std::int32_t diff;
      const auto count_extreme = [&](std::int32_t d) {
        if (++s.extreme_count[q] > 3) {
          s.diff[q] = d;
          s.extreme_count[q] = 0;
        }
      };
      if (multi == 0) {
        diff = ch.gps.decode(in, 0, 7);
        count_extreme(diff);
      } else if (multi < kGpsMulti) {
        diff = ch.gps.decode(in, wrap_mul(static_cast<std::int32_t>(multi), s.diff[q]),
                             multi < 10 ? 2 : 3);
      } else if (multi == kGpsMulti) {
        diff = ch.gps.decode(in, wrap_mul(static_cast<std::int32_t>(kGpsMulti), s.diff[q]), 4);
        count_extreme(diff);
      } else {
        const std::int32_t negative =
            static_cast<std::int32_t>(kGpsMulti) - static_cast<std::int32_t>(multi);  // -1 .. -10
        if (negative > kGpsMultiMinus) {
          diff = ch.gps.decode(in, wrap_mul(negative, s.diff[q]), 5);
        } else {
          diff = ch.gps.decode(in, wrap_mul(kGpsMultiMinus, s.diff[q]), 6);
          count_extreme(diff);
        }
      }
      s.time[q] += static_cast<std::uint64_t>(static_cast<std::int64_t>(diff));
    } else if (multi == kGpsMultiCodeFull) {
      s.next = (s.next + 1) & 3;
      const auto high = static_cast<std::uint32_t>(
          ch.gps.decode(in, static_cast<std::int32_t>(s.time[q] >> 32), 8));
      s.time[s.next] = static_cast<std::uint64_t>(high) << 32 | in.read_int();
      s.last = s.next;
      s.diff[s.last] = 0;
      s.extreme_count[s.last] = 0;
    } else {
      s.last = (q + multi - kGpsMultiCodeFull) & 3;
      continue;
    }
    return;
  }
}

}  // namespace sspc::io::laz::layered
