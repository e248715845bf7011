// POINT10: the 20 bytes of point format 0 (x, y, z i32; intensity u16;
// return bits u8; classification u8; scan angle i8; user data u8; point
// source u16). Version 2 conditions every prediction on the return
// (r, n): deltas of x and y by the median of the last five at that
// return, z by the last z at that return level, intensity by the last one
// at that return; version 1 uses the median of three deltas throughout.
#include <array>
#include <cstring>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/laz/laz_integer_coder.hpp"
#include "io/laz/laz_pointwise_items.hpp"

namespace sspc::io::laz {
namespace {

struct Point10 {
  std::int32_t x = 0, y = 0, z = 0;
  std::uint16_t intensity = 0;
  std::uint8_t bits = 0, classification = 0, scan_angle = 0, user_data = 0;
  std::uint16_t point_source = 0;

  void load(const std::uint8_t* p) {
    x = load_le<std::int32_t>(p);
    y = load_le<std::int32_t>(p + 4);
    z = load_le<std::int32_t>(p + 8);
    intensity = load_le<std::uint16_t>(p + 12);
    bits = p[14];
    classification = p[15];
    scan_angle = p[16];
    user_data = p[17];
    point_source = load_le<std::uint16_t>(p + 18);
  }
  void store(std::uint8_t* p) const {
    store_le<std::int32_t>(p, x);
    store_le<std::int32_t>(p + 4, y);
    store_le<std::int32_t>(p + 8, z);
    store_le<std::uint16_t>(p + 12, intensity);
    p[14] = bits;
    p[15] = classification;
    p[16] = scan_angle;
    p[17] = user_data;
    store_le<std::uint16_t>(p + 18, point_source);
  }
  unsigned return_number() const { return bits & 7u; }
  unsigned return_count() const { return (bits >> 3) & 7u; }
  unsigned scan_direction() const { return (bits >> 6) & 1u; }
};

std::int32_t wrap_add(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}
std::int32_t wrap_sub(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) - static_cast<std::uint32_t>(b));
}

// Context of (n, r): the regular combinations get 0..14, the odd ones
// (r = 0, r > n, ...) still distinct contexts rather than an error.
constexpr std::uint8_t kReturnMap[8][8] = {
    {15, 14, 13, 12, 11, 10, 9, 8},  {14, 0, 1, 3, 6, 10, 10, 9},
    {13, 1, 2, 4, 7, 11, 11, 10},    {12, 3, 4, 5, 8, 12, 12, 11},
    {11, 6, 7, 8, 9, 13, 13, 12},    {10, 10, 11, 12, 13, 14, 14, 13},
    {9, 10, 11, 12, 13, 14, 15, 14}, {8, 9, 10, 11, 12, 13, 14, 15}};
// |n - r|: how far down the pulse a return is, for z.
constexpr std::uint8_t kReturnLevel[8][8] = {
    {0, 1, 2, 3, 4, 5, 6, 7}, {1, 0, 1, 2, 3, 4, 5, 6}, {2, 1, 0, 1, 2, 3, 4, 5},
    {3, 2, 1, 0, 1, 2, 3, 4}, {4, 3, 2, 1, 0, 1, 2, 3}, {5, 4, 3, 2, 1, 0, 1, 2},
    {6, 5, 4, 3, 2, 1, 0, 1}, {7, 6, 5, 4, 3, 2, 1, 0}};

// LASzip's running median of five: not the exact median of the last five
// values but a cheaper insertion that alternates sides. The format is
// defined by it, so it is reproduced step for step.
class Median5 {
 public:
  void reset() {
    v_.fill(0);
    high_ = true;
  }
  std::int32_t get() const { return v_[2]; }
  void add(std::int32_t x) {
    if (high_) {
      if (x < v_[2]) {
        v_[4] = v_[3];
        v_[3] = v_[2];
        if (x < v_[0]) {
          v_[2] = v_[1];
          v_[1] = v_[0];
          v_[0] = x;
        } else if (x < v_[1]) {
          v_[2] = v_[1];
          v_[1] = x;
        } else {
          v_[2] = x;
        }
      } else {
        if (x < v_[3]) {
          v_[4] = v_[3];
          v_[3] = x;
        } else {
          v_[4] = x;
        }
        high_ = false;
      }
    } else {
      if (v_[2] < x) {
        v_[0] = v_[1];
        v_[1] = v_[2];
        if (v_[4] < x) {
          v_[2] = v_[3];
          v_[3] = v_[4];
          v_[4] = x;
        } else if (v_[3] < x) {
          v_[2] = v_[3];
          v_[3] = x;
        } else {
          v_[2] = x;
        }
      } else {
        if (v_[1] < x) {
          v_[0] = v_[1];
          v_[1] = x;
        } else {
          v_[0] = x;
        }
        high_ = true;
      }
    }
  }

 private:
  std::array<std::int32_t, 5> v_{};
  bool high_ = true;
};

// 256 symbol models indexed by the previous byte, made on first use: most
// files touch a handful, and a chunk start resets only those.
class ByteContextModels : public ContextModels {
 public:
  ByteContextModels() : ContextModels(256, 256) {}
};

class Point10V2 final : public PointwiseItemCodec {
 public:
  Point10V2()
      : changed_(64), scan_angle_{ArithmeticSymbolModel(256), ArithmeticSymbolModel(256)},
        intensity_(16, 4), point_source_(16), dx_(32, 2), dy_(32, 22), z_(32, 20) {}

  void init(const std::uint8_t* first) override {
    changed_.reset();
    scan_angle_[0].reset();
    scan_angle_[1].reset();
    bit_byte_.reset();
    classification_.reset();
    user_data_.reset();
    intensity_.reset();
    point_source_.reset();
    dx_.reset();
    dy_.reset();
    z_.reset();
    for (auto& m : x_median_) m.reset();
    for (auto& m : y_median_) m.reset();
    last_intensity_.fill(0);
    last_height_.fill(0);
    last_.load(first);
    last_.intensity = 0;
  }

  void decode(ArithmeticDecoder& in, std::uint8_t* item) override {
    const std::uint32_t changed = in.decode_symbol(changed_);
    if (changed & 32u) last_.bits = static_cast<std::uint8_t>(in.decode_symbol(bit_byte_[last_.bits]));
    const unsigned r = last_.return_number(), n = last_.return_count();
    const unsigned m = kReturnMap[n][r], l = kReturnLevel[n][r];
    if (changed & 16u) {
      last_intensity_[m] = static_cast<std::uint16_t>(intensity_.decode(in, last_intensity_[m], m < 3 ? m : 3));
    }
    last_.intensity = last_intensity_[m];
    if (changed & 8u) {
      last_.classification = static_cast<std::uint8_t>(in.decode_symbol(classification_[last_.classification]));
    }
    if (changed & 4u) {
      const std::uint32_t delta = in.decode_symbol(scan_angle_[last_.scan_direction()]);
      last_.scan_angle = static_cast<std::uint8_t>(delta + last_.scan_angle);
    }
    if (changed & 2u) last_.user_data = static_cast<std::uint8_t>(in.decode_symbol(user_data_[last_.user_data]));
    if (changed & 1u) {
      last_.point_source = static_cast<std::uint16_t>(point_source_.decode(in, last_.point_source));
    }
    const std::uint32_t single = n == 1 ? 1u : 0u;
    const std::int32_t dx = dx_.decode(in, x_median_[m].get(), single);
    last_.x = wrap_add(last_.x, dx);
    x_median_[m].add(dx);
    std::uint32_t k = dx_.k();
    const std::int32_t dy = dy_.decode(in, y_median_[m].get(), single + (k < 20 ? k & ~1u : 20u));
    last_.y = wrap_add(last_.y, dy);
    y_median_[m].add(dy);
    k = (dx_.k() + dy_.k()) / 2;
    last_.z = z_.decode(in, last_height_[l], single + (k < 18 ? k & ~1u : 18u));
    last_height_[l] = last_.z;
    last_.store(item);
  }

  void encode(ArithmeticEncoder& out, const std::uint8_t* item) override {
    Point10 p;
    p.load(item);
    const unsigned r = p.return_number(), n = p.return_count();
    const unsigned m = kReturnMap[n][r], l = kReturnLevel[n][r];
    const std::uint32_t changed = (std::uint32_t{last_.bits != p.bits} << 5) |
                                  (std::uint32_t{last_intensity_[m] != p.intensity} << 4) |
                                  (std::uint32_t{last_.classification != p.classification} << 3) |
                                  (std::uint32_t{last_.scan_angle != p.scan_angle} << 2) |
                                  (std::uint32_t{last_.user_data != p.user_data} << 1) |
                                  std::uint32_t{last_.point_source != p.point_source};
    out.encode_symbol(changed_, changed);
    if (changed & 32u) out.encode_symbol(bit_byte_[last_.bits], p.bits);
    if (changed & 16u) {
      intensity_.encode(out, last_intensity_[m], p.intensity, m < 3 ? m : 3);
      last_intensity_[m] = p.intensity;
    }
    if (changed & 8u) out.encode_symbol(classification_[last_.classification], p.classification);
    if (changed & 4u) {
      out.encode_symbol(scan_angle_[p.scan_direction()],
                        static_cast<std::uint8_t>(p.scan_angle - last_.scan_angle));
    }
    if (changed & 2u) out.encode_symbol(user_data_[last_.user_data], p.user_data);
    if (changed & 1u) point_source_.encode(out, last_.point_source, p.point_source);
    const std::uint32_t single = n == 1 ? 1u : 0u;
    const std::int32_t dx = wrap_sub(p.x, last_.x);
    dx_.encode(out, x_median_[m].get(), dx, single);
    x_median_[m].add(dx);
    std::uint32_t k = dx_.k();
    const std::int32_t dy = wrap_sub(p.y, last_.y);
    dy_.encode(out, y_median_[m].get(), dy, single + (k < 20 ? k & ~1u : 20u));
    y_median_[m].add(dy);
    k = (dx_.k() + dy_.k()) / 2;
    z_.encode(out, last_height_[l], p.z, single + (k < 18 ? k & ~1u : 18u));
    last_height_[l] = p.z;
    last_ = p;
  }

 private:
  ArithmeticSymbolModel changed_;
  std::array<ArithmeticSymbolModel, 2> scan_angle_;
  ByteContextModels bit_byte_, classification_, user_data_;
  IntegerCoder intensity_, point_source_, dx_, dy_, z_;
  std::array<Median5, 16> x_median_, y_median_;
  std::array<std::uint16_t, 16> last_intensity_{};
  std::array<std::int32_t, 8> last_height_{};
  Point10 last_;
};

class Point10V1 final : public PointwiseItemCodec {
 public:
  Point10V1()
      : changed_(64), dx_(32), dy_(32, 20), z_(32, 20), intensity_(16), scan_angle_(8, 2),
        point_source_(16) {}

  void init(const std::uint8_t* first) override {
    changed_.reset();
    bit_byte_.reset();
    classification_.reset();
    user_data_.reset();
    dx_.reset();
    dy_.reset();
    z_.reset();
    intensity_.reset();
    scan_angle_.reset();
    point_source_.reset();
    x_diff_.fill(0);
    y_diff_.fill(0);
    next_ = 0;
    last_.load(first);
  }

  void decode(ArithmeticDecoder& in, std::uint8_t* item) override {
    const std::int32_t dx = dx_.decode(in, median3(x_diff_));
    last_.x = wrap_add(last_.x, dx);
    std::uint32_t k = dx_.k();
    const std::int32_t dy = dy_.decode(in, median3(y_diff_), k < 19 ? k : 19);
    last_.y = wrap_add(last_.y, dy);
    k = (k + dy_.k()) / 2;
    last_.z = z_.decode(in, last_.z, k < 19 ? k : 19);
    const std::uint32_t changed = in.decode_symbol(changed_);
    if (changed & 32u) last_.intensity = static_cast<std::uint16_t>(intensity_.decode(in, last_.intensity));
    if (changed & 16u) last_.bits = static_cast<std::uint8_t>(in.decode_symbol(bit_byte_[last_.bits]));
    if (changed & 8u) {
      last_.classification = static_cast<std::uint8_t>(in.decode_symbol(classification_[last_.classification]));
    }
    if (changed & 4u) {
      last_.scan_angle = static_cast<std::uint8_t>(scan_angle_.decode(in, last_.scan_angle, k < 3 ? 1u : 0u));
    }
    if (changed & 2u) last_.user_data = static_cast<std::uint8_t>(in.decode_symbol(user_data_[last_.user_data]));
    if (changed & 1u) {
      last_.point_source = static_cast<std::uint16_t>(point_source_.decode(in, last_.point_source));
    }
    x_diff_[next_] = dx;
    y_diff_[next_] = dy;
    next_ = next_ == 2 ? 0 : next_ + 1;
    last_.store(item);
  }

  void encode(ArithmeticEncoder&, const std::uint8_t*) override {
    throw Error(ErrorCode::Internal, "laz: POINT10 version 1 is decoded only");
  }

 private:
  static std::int32_t median3(const std::array<std::int32_t, 3>& d) {
    if (d[0] < d[1]) {
      if (d[1] < d[2]) return d[1];
      return d[0] < d[2] ? d[2] : d[0];
    }
    if (d[0] < d[2]) return d[0];
    return d[1] < d[2] ? d[2] : d[1];
  }

  ArithmeticSymbolModel changed_;
  ByteContextModels bit_byte_, classification_, user_data_;
  IntegerCoder dx_, dy_, z_, intensity_, scan_angle_, point_source_;
  std::array<std::int32_t, 3> x_diff_{}, y_diff_{};
  int next_ = 0;
  Point10 last_;
};

}  // namespace

std::unique_ptr<PointwiseItemCodec> make_point10_v1() { return std::make_unique<Point10V1>(); }
std::unique_ptr<PointwiseItemCodec> make_point10_v2() { return std::make_unique<Point10V2>(); }

}  // namespace sspc::io::laz
