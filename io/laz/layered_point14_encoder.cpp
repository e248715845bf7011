// Point14 (item versions 3 and 4), encoding: every field is coded into its
// layer for every point, and a layer whose field never changed in the
// chunk is dropped (its decoder then repeats the first point's value). The
// z layer is always kept, as LASzip keeps it.
#include <cmath>

#include "io/laz/layered_item_codecs.hpp"

namespace sspc::io::laz::layered {
namespace {

std::int32_t wrap_sub(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) - static_cast<std::uint32_t>(b));
}
std::int32_t wrap_mul(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) * static_cast<std::uint32_t>(b));
}

// The difference of two GPS times (as their bits) and whether it fits in
// 32 bits.
bool fits_32(std::uint64_t a, std::uint64_t b, std::int32_t& diff) {
  const auto d64 = static_cast<std::int64_t>(a - b);
  diff = static_cast<std::int32_t>(d64);
  return d64 == diff;
}

// The multiplier of the last difference nearest this one, rounded half away
// from zero in float as LASzip rounds it. Only its range matters past
// +-kGpsMulti, so it is clamped first (the cast would overflow otherwise).
std::int32_t gps_multiplier(std::int32_t diff, std::int32_t last_diff) {
  float f = static_cast<float>(diff) / static_cast<float>(last_diff);
  if (!(f < 1e6f)) f = 1e6f;
  if (f < -1e6f) f = -1e6f;
  return f >= 0 ? static_cast<std::int32_t>(f + 0.5f) : static_cast<std::int32_t>(f - 0.5f);
}

}  // namespace

void Point14Encoder::start(const std::uint8_t* first, std::uint32_t& context) {
  Point14 seed;
  seed.load(first);
  for (auto& c : channels_) c.reset();
  current_ = seed.scanner_channel;
  channels_[current_] = std::make_unique<Point14Channel>(seed);
  changed_.fill(false);
  changed_[kXy] = changed_[kZ] = true;
  context = current_;
}

void Point14Encoder::encode(const std::uint8_t* record, std::uint32_t& context) {
  Point14 p;
  p.load(record);
  ArithmeticEncoder& xy = layers_[kXy];
  Point14Channel* ch = channels_[current_].get();

  const std::uint32_t lpr = (ch->last.return_number == 1 ? 1u : 0u) |
                            (ch->last.return_number >= ch->last.number_of_returns ? 2u : 0u) |
                            (ch->last.gps_time_change ? 4u : 0u);
  const std::uint32_t channel = p.scanner_channel;
  // Changes are judged against the last point of the point's own channel
  // when that channel has one, else against the channel it is seeded from.
  const Point14* before = &ch->last;
  if (channel != current_ && channels_[channel]) before = &channels_[channel]->last;

  const bool point_source_change = p.point_source != before->point_source;
  // Bits, not values: -0.0 and NaNs must come back as they were.
  const bool gps_time_change = p.gps_time != before->gps_time;
  const bool scan_angle_change = p.scan_angle != before->scan_angle;
  const std::uint32_t last_n = before->number_of_returns;
  const std::uint32_t last_r = before->return_number;
  const std::uint32_t n = p.number_of_returns;
  const std::uint32_t r = p.return_number;

  std::uint32_t changed = (channel != current_ ? 1u << 6 : 0u) |
                          (point_source_change ? 1u << 5 : 0u) | (gps_time_change ? 1u << 4 : 0u) |
                          (scan_angle_change ? 1u << 3 : 0u) | (n != last_n ? 1u << 2 : 0u);
  if (r != last_r) {
    if (r == ((last_r + 1) & 15)) {
      changed |= 1;
    } else if (r == ((last_r + 15) & 15)) {
      changed |= 2;
    } else {
      changed |= 3;
    }
  }
  xy.encode_symbol(ch->changed_values[lpr], changed);

  if (channel != current_) {
    const std::uint32_t step = (channel + kChannels - current_ - 1) % kChannels;
    xy.encode_symbol(ch->scanner_channel, step);
    if (!channels_[channel]) channels_[channel] = std::make_unique<Point14Channel>(ch->last);
    current_ = channel;
    context = channel;
    ch = channels_[channel].get();
  }
  if (version_ >= 4) context = current_;
  Point14& last = ch->last;

  if (n != last_n) xy.encode_symbol(ch->number_of_returns[last_n], n);
  if ((changed & 3) == 3) {
    if (gps_time_change) {
      xy.encode_symbol(ch->return_number[last_r], r);
    } else {
      // r = (last_r + sym + 2) mod 16, sym in 0..12
      xy.encode_symbol(ch->return_number_gps_same, (r + 16 - last_r - 2) & 15);
    }
  }

  const std::uint32_t m = return_map_6(n, r);
  const std::uint32_t l = return_level_8(n, r);
  const std::uint32_t cpr = (r == 1 ? 2u : 0u) | (r >= n ? 1u : 0u);
  const std::uint32_t single = n == 1 ? 1u : 0u;

  const std::uint32_t xy_ctx = (m << 1) | (gps_time_change ? 1u : 0u);
  {
    StreamingMedian5& mx = ch->x_median[xy_ctx];
    const std::int32_t dx = wrap_sub(p.x, last.x);
    ch->dx.encode(xy, mx.get(), dx, single);
    mx.add(dx);
    StreamingMedian5& my = ch->y_median[xy_ctx];
    const std::int32_t dy = wrap_sub(p.y, last.y);
    ch->dy.encode(xy, my.get(), dy, single + k_context(ch->dx.k(), 20));
    my.add(dy);
  }

  {
    const std::uint32_t k = (ch->dx.k() + ch->dy.k()) / 2;
    ch->z.encode(layers_[kZ], ch->last_z[l], p.z, single + k_context(k, 18));
    ch->last_z[l] = p.z;
  }

  {
    if (p.classification != last.classification) changed_[kClassification] = true;
    const std::uint32_t ctx = ((last.classification & 0x1Fu) << 1) + (cpr == 3 ? 1u : 0u);
    layers_[kClassification].encode_symbol(ch->classification[ctx],
                                           p.classification);
  }

  {
    const std::uint32_t before_flags = last.coded_flags();
    const std::uint32_t flags = p.coded_flags();
    if (flags != before_flags) changed_[kFlags] = true;
    layers_[kFlags].encode_symbol(ch->flags[before_flags], flags);
  }

  {
    if (p.intensity != last.intensity) changed_[kIntensity] = true;
    const std::uint32_t ctx = (cpr << 1) | (gps_time_change ? 1u : 0u);
    ch->intensity.encode(layers_[kIntensity], ch->last_intensity[ctx], p.intensity, cpr);
    ch->last_intensity[ctx] = p.intensity;
  }

  if (scan_angle_change) {
    changed_[kScanAngle] = true;
    ch->scan_angle.encode(layers_[kScanAngle], last.scan_angle, p.scan_angle,
                          gps_time_change ? 1 : 0);
  }

  {
    if (p.user_data != last.user_data) changed_[kUserData] = true;
    layers_[kUserData].encode_symbol(ch->user_data[last.user_data / 4],
                                     p.user_data);
  }

  if (point_source_change) {
    changed_[kPointSource] = true;
    ch->point_source.encode(layers_[kPointSource], last.point_source, p.point_source, 0);
  }

  if (gps_time_change) {
    changed_[kGpsTime] = true;
    encode_gps_time(*ch, p.gps_time);
  }

  last = p;
  last.gps_time_change = gps_time_change;
}

void Point14Encoder::encode_gps_time(Point14Channel& ch, std::uint64_t time) {
  ArithmeticEncoder& out = layers_[kGpsTime];
  GpsSequences& s = ch.gps_sequences;
  // Another sequence the time fits in 32 bits of, 1..3 steps on, or 0.
  const auto other_sequence = [&]() -> std::uint32_t {
    for (std::uint32_t i = 1; i < 4; ++i) {
      std::int32_t d;
      if (fits_32(time, s.time[(s.last + i) & 3], d)) return i;
    }
    return 0;
  };
  const auto start_sequence = [&](ArithmeticSymbolModel& model, std::uint32_t symbol) {
    out.encode_symbol(model, symbol);
    ch.gps.encode(out, static_cast<std::int32_t>(s.time[s.last] >> 32),
                  static_cast<std::int32_t>(time >> 32), 8);
    out.write_int(static_cast<std::uint32_t>(time));
    s.next = (s.next + 1) & 3;
    s.last = s.next;
    s.diff[s.last] = 0;
    s.extreme_count[s.last] = 0;
  };
  // At most one switch: the time fits the sequence switched to.
  for (;;) {
    const std::uint32_t q = s.last;
    std::int32_t diff;
    const bool fits = fits_32(time, s.time[q], diff);
    if (s.diff[q] == 0) {
      if (fits) {
        out.encode_symbol(ch.gps_zero_diff, 0);
        ch.gps.encode(out, 0, diff, 0);
        s.diff[q] = diff;
        s.extreme_count[q] = 0;
      } else if (const std::uint32_t i = other_sequence(); i != 0) {
        out.encode_symbol(ch.gps_zero_diff, i + 1);
        s.last = (q + i) & 3;
        continue;
      } else {
        start_sequence(ch.gps_zero_diff, 1);
      }
      s.time[s.last] = time;
      return;
    }
    if (fits) {
      const auto count_extreme = [&]() {
        if (++s.extreme_count[q] > 3) {
          s.diff[q] = diff;
          s.extreme_count[q] = 0;
        }
      };
      const std::int32_t multi = gps_multiplier(diff, s.diff[q]);
      if (multi == 1) {
        out.encode_symbol(ch.gps_multi, 1);
        ch.gps.encode(out, s.diff[q], diff, 1);
        s.extreme_count[q] = 0;
      } else if (multi > 0) {
        if (multi < static_cast<std::int32_t>(kGpsMulti)) {
          out.encode_symbol(ch.gps_multi, static_cast<std::uint32_t>(multi));
          ch.gps.encode(out, wrap_mul(multi, s.diff[q]), diff, multi < 10 ? 2 : 3);
        } else {
          out.encode_symbol(ch.gps_multi, kGpsMulti);
          ch.gps.encode(out, wrap_mul(static_cast<std::int32_t>(kGpsMulti), s.diff[q]), diff, 4);
          count_extreme();
        }
      } else if (multi < 0) {
        if (multi > kGpsMultiMinus) {
          out.encode_symbol(ch.gps_multi, static_cast<std::uint32_t>(
                                              static_cast<std::int32_t>(kGpsMulti) - multi));
          ch.gps.encode(out, wrap_mul(multi, s.diff[q]), diff, 5);
        } else {
          out.encode_symbol(
              ch.gps_multi,
              static_cast<std::uint32_t>(static_cast<std::int32_t>(kGpsMulti) - kGpsMultiMinus));
          ch.gps.encode(out, wrap_mul(kGpsMultiMinus, s.diff[q]), diff, 6);
          count_extreme();
        }
      } else {
        out.encode_symbol(ch.gps_multi, 0);
        ch.gps.encode(out, 0, diff, 7);
        count_extreme();
      }
    } else if (const std::uint32_t i = other_sequence(); i != 0) {
      out.encode_symbol(ch.gps_multi, kGpsMultiCodeFull + i);
      s.last = (q + i) & 3;
      continue;
    } else {
      start_sequence(ch.gps_multi, kGpsMultiCodeFull);
    }
    s.time[s.last] = time;
    return;
  }
}

void Point14Encoder::finish(std::vector<std::vector<std::uint8_t>>& layers) {
  for (std::size_t i = 0; i < kPoint14Layers; ++i) {
    std::vector<std::uint8_t> bytes = layers_[i].finish();
    if (!changed_[i]) bytes.clear();
    layers.push_back(std::move(bytes));
  }
}

}  // namespace sspc::io::laz::layered
