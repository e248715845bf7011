#pragma once
// The layered item codecs of LASzip (item versions 3 and 4), one class per
// item and direction, used by laz_layered_chunk.cpp for one chunk each.
// Encoder and decoder of an item share their state type, so both walk the
// same models in the same order.
//
// Scanner channels: Point14 keeps four sets of models and predictions, one
// per scanner channel, created when a channel first appears in the chunk
// (from the last point of the channel before it). It passes the channel
// on to the items after it as `context`. Version 3 sets the context only on
// a point whose channel differs from the one before (it is 0 otherwise), and
// its items keep predicting from the previous channel's last values when
// they switch to a channel they already know; version 4 always passes the
// channel and always switches. Files depend on both behaviours, so both are
// reproduced exactly.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "io/laz/laz_arithmetic_coder.hpp"
#include "io/laz/laz_integer_coder.hpp"
#include "io/laz/laz_layered_chunk.hpp"

namespace sspc::io::laz::layered {

// The layers of a Point14 item, in the order the chunk stores their sizes.
enum Layer14 : std::size_t {
  kXy = 0,
  kZ,
  kClassification,
  kFlags,
  kIntensity,
  kScanAngle,
  kUserData,
  kPointSource,
  kGpsTime
};


using Layer = std::span<const std::uint8_t>;

inline constexpr std::size_t kPoint14Size = 30;
inline constexpr std::size_t kRgb14Size = 6;
inline constexpr std::size_t kRgbNir14Size = 8;
inline constexpr std::size_t kPoint14Layers = 9;
inline constexpr std::uint32_t kChannels = 4;

// A decoder for a layer the chunk has and the reader wants; none for a
// zero-byte or unwanted layer (its field then keeps its last value).
inline std::optional<ArithmeticDecoder> open_layer(Layer bytes, bool wanted) {
  if (!wanted || bytes.empty()) return std::nullopt;
  return std::optional<ArithmeticDecoder>(std::in_place, bytes);
}

// The fields of a point format 6 record (30 bytes: x, y, z i32; intensity
// u16; return number | number of returns << 4; classification flags |
// scanner channel << 4 | scan direction << 6 | edge of flight line << 7;
// classification u8; user data u8; scan angle i16; point source id u16; GPS
// time f64, kept as its bits).
struct Point14 {
  std::int32_t x = 0, y = 0, z = 0;
  std::uint16_t intensity = 0;
  std::uint8_t return_number = 0, number_of_returns = 0;
  std::uint8_t classification_flags = 0, scanner_channel = 0;
  std::uint8_t scan_direction = 0, edge_of_flight_line = 0;
  std::uint8_t classification = 0, user_data = 0;
  std::int16_t scan_angle = 0;
  std::uint16_t point_source = 0;
  std::uint64_t gps_time = 0;
  // Whether this point's GPS time differed from the one before it in its
  // channel: a context for the next point, not a field.
  bool gps_time_change = false;

  void load(const std::uint8_t* record);
  void store(std::uint8_t* record) const;
  // Classification flags, scan direction and edge of flight line as the
  // flags layer codes them (6 bits; the channel has its own symbol).
  std::uint32_t coded_flags() const {
    return static_cast<std::uint32_t>(edge_of_flight_line) << 5 |
           static_cast<std::uint32_t>(scan_direction) << 4 | classification_flags;
  }
};

// The median of the last five values, kept sorted with the insertion order
// the format defines (it alternates replacing from the high and low end).
class StreamingMedian5 {
 public:
  std::int32_t get() const { return values_[2]; }
  void add(std::int32_t v);

 private:
  std::array<std::int32_t, 5> values_{};
  bool high_ = true;
};

inline void StreamingMedian5::add(std::int32_t v) {
  auto& s = values_;
  if (high_) {
    if (v < s[2]) {
      s[4] = s[3];
      s[3] = s[2];
      if (v < s[0]) {
        s[2] = s[1];
        s[1] = s[0];
        s[0] = v;
      } else if (v < s[1]) {
        s[2] = s[1];
        s[1] = v;
      } else {
        s[2] = v;
      }
    } else {
      if (v < s[3]) {
        s[4] = s[3];
        s[3] = v;
      } else {
        s[4] = v;
      }
      high_ = false;
    }
  } else {
    if (s[2] < v) {
      s[0] = s[1];
      s[1] = s[2];
      if (s[4] < v) {
        s[2] = s[3];
        s[3] = s[4];
        s[4] = v;
      } else if (s[3] < v) {
        s[2] = s[3];
        s[3] = v;
      } else {
        s[2] = v;
      }
    } else {
      if (s[1] < v) {
        s[0] = s[1];
        s[1] = v;
      } else {
        s[0] = v;
      }
      high_ = true;
    }
  }
}

// Up to four interleaved GPS time sequences per channel; a new time either
// continues the current one (as a multiple of its last difference), returns
// to another, or starts one.
struct GpsSequences {
  std::uint32_t last = 0, next = 0;
  std::array<std::uint64_t, 4> time{};
  std::array<std::int32_t, 4> diff{};
  std::array<std::int32_t, 4> extreme_count{};
};

inline constexpr std::uint32_t kGpsMulti = 500;
inline constexpr std::int32_t kGpsMultiMinus = -10;
inline constexpr std::uint32_t kGpsMultiCodeFull = 511;  // kGpsMulti - kGpsMultiMinus + 1
inline constexpr std::uint32_t kGpsMultiSymbols = 515;   // + 3 switches to another sequence

// Models and predictions of one scanner channel of Point14.
struct Point14Channel {
  explicit Point14Channel(const Point14& seed);

  Point14 last;
  // channel/returns/xy layer
  std::vector<ArithmeticSymbolModel> changed_values;  // 8 of 128 symbols
  ArithmeticSymbolModel scanner_channel{3};
  ContextModels number_of_returns{16, 16}, return_number{16, 16};
  ArithmeticSymbolModel return_number_gps_same{13};
  IntegerCoder dx{32, 2}, dy{32, 22};
  std::array<StreamingMedian5, 12> x_median, y_median;
  // z layer
  IntegerCoder z{32, 20};
  std::array<std::int32_t, 8> last_z{};
  // classification, flags and user data layers
  ContextModels classification{64, 256}, flags{64, 64}, user_data{64, 256};
  // intensity, scan angle and point source layers
  IntegerCoder intensity{16, 4};
  std::array<std::uint16_t, 8> last_intensity{};
  IntegerCoder scan_angle{16, 2};
  IntegerCoder point_source{16, 1};
  // GPS time layer
  ArithmeticSymbolModel gps_multi{kGpsMultiSymbols}, gps_zero_diff{5};
  IntegerCoder gps{32, 9};
  GpsSequences gps_sequences;
};

// The return map (6 classes) of a point with n returns and return number r,
// a context for x and y; the format's table.
std::uint32_t return_map_6(std::uint32_t n, std::uint32_t r);
// |n - r| capped at 7: the context for z.
inline std::uint32_t return_level_8(std::uint32_t n, std::uint32_t r) {
  const std::uint32_t d = n > r ? n - r : r - n;
  return d < 7 ? d : 7;
}
// The k of the x (and y) corrector as the next coordinate's context: even,
// at most `cap`.
inline std::uint32_t k_context(std::uint32_t k, std::uint32_t cap) {
  return k < cap ? (k & ~1u) : cap;
}

class Point14Decoder {
 public:
  Point14Decoder(std::uint16_t version, const LayeredSelection& selection)
      : version_(version), selection_(selection) {}
  void start(const std::uint8_t* first, std::span<const Layer, kPoint14Layers> layers,
             std::uint32_t& context);
  void decode(std::uint8_t* record, std::uint32_t& context);
  // The index of the first layer whose stream ended before its points did,
  // or -1.
  int overran_layer() const;

 private:
  void decode_gps_time(Point14Channel& ch);

  std::uint16_t version_;
  LayeredSelection selection_;
  std::array<std::optional<ArithmeticDecoder>, kPoint14Layers> layers_;
  std::array<std::unique_ptr<Point14Channel>, kChannels> channels_;
  std::uint32_t current_ = 0;
};

class Point14Encoder {
 public:
  explicit Point14Encoder(std::uint16_t version) : version_(version) {}
  void start(const std::uint8_t* first, std::uint32_t& context);
  void encode(const std::uint8_t* record, std::uint32_t& context);
  // Appends the 9 layers; a field that never changed gets an empty one.
  void finish(std::vector<std::vector<std::uint8_t>>& layers);

 private:
  void encode_gps_time(Point14Channel& ch, std::uint64_t time);

  std::uint16_t version_;
  std::array<ArithmeticEncoder, kPoint14Layers> layers_;
  std::array<bool, kPoint14Layers> changed_{};
  std::array<std::unique_ptr<Point14Channel>, kChannels> channels_;
  std::uint32_t current_ = 0;
};

// Rgb14 (6 bytes) and RgbNir14 (8 bytes: its NIR is a layer of its own).
struct RgbChannel {
  explicit RgbChannel(const std::array<std::uint16_t, 4>& seed);
  std::array<std::uint16_t, 4> last;
  ArithmeticSymbolModel rgb_used{128};
  std::vector<ArithmeticSymbolModel> rgb_diff;  // 6 of 256 symbols
  ArithmeticSymbolModel nir_used{4};
  std::vector<ArithmeticSymbolModel> nir_diff;  // 2 of 256 symbols
};

// The per-channel state of an item after Point14 and the version's rule
// for which channel's last values predict the next record.
template <class Channel>
class ChannelSwitch {
 public:
  explicit ChannelSwitch(std::uint16_t version) : version_(version) {}
  template <class Seed>
  void start(std::uint32_t context, const Seed& seed) {
    current_ = context & (kChannels - 1);
    channels_[current_] = std::make_unique<Channel>(seed);
  }
  // Follows `context` for this record; `models` and `last` are the channel
  // whose models code it and the one whose last values predict it.
  void follow(std::uint32_t context, Channel*& models, Channel*& last) {
    Channel* previous = channels_[current_].get();
    last = previous;
    context &= kChannels - 1;
    if (context != current_) {
      current_ = context;
      if (!channels_[current_]) {
        channels_[current_] = std::make_unique<Channel>(previous->last);
        last = channels_[current_].get();
      } else if (version_ >= 4) {
        last = channels_[current_].get();
      }
    }
    models = channels_[current_].get();
  }

 private:
  std::uint16_t version_;
  std::array<std::unique_ptr<Channel>, kChannels> channels_;
  std::uint32_t current_ = 0;
};

class RgbDecoder {
 public:
  RgbDecoder(std::uint16_t version, bool nir, const LayeredSelection& selection)
      : nir_(nir), selection_(selection), channels_(version) {}
  std::size_t layer_count() const { return nir_ ? 2 : 1; }
  void start(const std::uint8_t* first, std::span<const Layer> layers, std::uint32_t context);
  void decode(std::uint8_t* record, std::uint32_t context);
  int overran_layer() const;

 private:
  bool nir_;
  LayeredSelection selection_;
  std::optional<ArithmeticDecoder> rgb_, nir_layer_;
  ChannelSwitch<RgbChannel> channels_;
};

class RgbEncoder {
 public:
  RgbEncoder(std::uint16_t version, bool nir) : nir_(nir), channels_(version) {}
  void start(const std::uint8_t* first, std::uint32_t context);
  void encode(const std::uint8_t* record, std::uint32_t context);
  void finish(std::vector<std::vector<std::uint8_t>>& layers);

 private:
  bool nir_;
  ArithmeticEncoder rgb_, nir_layer_;
  bool rgb_changed_ = false, nir_changed_ = false;
  ChannelSwitch<RgbChannel> channels_;
};

// WavePacket14 (29 bytes: descriptor index u8, offset u64, packet size
// u32, return point f32, dx dy dz f32; the floats coded as their bits).
inline constexpr std::size_t kWavePacket14Size = 29;

struct WaveChannel {
  explicit WaveChannel(const std::array<std::uint8_t, kWavePacket14Size>& seed)
      : last(seed), offset_diff(4, ArithmeticSymbolModel(4)) {}
  std::array<std::uint8_t, kWavePacket14Size> last;
  ArithmeticSymbolModel packet_index{256};
  std::vector<ArithmeticSymbolModel> offset_diff;  // by the last offset symbol
  IntegerCoder offset{32, 1}, packet_size{32, 1}, return_point{32, 1}, xyz{32, 3};
  std::int32_t last_offset_diff = 0;
  std::uint32_t last_offset_symbol = 0;
};

class WaveDecoder {
 public:
  WaveDecoder(std::uint16_t version, const LayeredSelection& selection)
      : selection_(selection), channels_(version) {}
  void start(const std::uint8_t* first, Layer layer, std::uint32_t context);
  void decode(std::uint8_t* record, std::uint32_t context);
  bool overran() const { return layer_ && layer_->overran(); }

 private:
  LayeredSelection selection_;
  std::optional<ArithmeticDecoder> layer_;
  ChannelSwitch<WaveChannel> channels_;
};

class WaveEncoder {
 public:
  explicit WaveEncoder(std::uint16_t version) : channels_(version) {}
  void start(const std::uint8_t* first, std::uint32_t context);
  void encode(const std::uint8_t* record, std::uint32_t context);
  void finish(std::vector<std::vector<std::uint8_t>>& layers);

 private:
  ArithmeticEncoder layer_;
  bool changed_ = false;
  ChannelSwitch<WaveChannel> channels_;
};

// Byte14: one layer per extra byte.
struct ByteChannel {
  explicit ByteChannel(const std::vector<std::uint8_t>& seed);
  std::vector<std::uint8_t> last;
  std::vector<ArithmeticSymbolModel> models;  // one of 256 symbols per byte
};

class ByteDecoder {
 public:
  ByteDecoder(std::uint16_t version, std::size_t count, const LayeredSelection& selection)
      : count_(count), selection_(selection), channels_(version) {}
  std::size_t layer_count() const { return count_; }
  void start(const std::uint8_t* first, std::span<const Layer> layers, std::uint32_t context);
  void decode(std::uint8_t* record, std::uint32_t context);
  int overran_layer() const;

 private:
  std::size_t count_;
  LayeredSelection selection_;
  std::vector<std::optional<ArithmeticDecoder>> layers_;
  ChannelSwitch<ByteChannel> channels_;
};

class ByteEncoder {
 public:
  ByteEncoder(std::uint16_t version, std::size_t count)
      : count_(count), layers_(count), changed_(count, false), channels_(version) {}
  void start(const std::uint8_t* first, std::uint32_t context);
  void encode(const std::uint8_t* record, std::uint32_t context);
  void finish(std::vector<std::vector<std::uint8_t>>& layers);

 private:
  std::size_t count_;
  std::vector<ArithmeticEncoder> layers_;
  std::vector<bool> changed_;
  ChannelSwitch<ByteChannel> channels_;
};

}  // namespace sspc::io::laz::layered
