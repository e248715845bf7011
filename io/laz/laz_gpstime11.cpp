// GPSTIME11: the f64 GPS time, coded as the integer difference of its bit
// pattern from the previous one. Version 2 predicts the difference as a
// multiple of the last one and keeps four time sequences (interleaved
// flight lines) to switch between; version 1 keeps one.
#include <array>
#include <cmath>
#include <limits>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/laz/laz_integer_coder.hpp"
#include "io/laz/laz_pointwise_items.hpp"

namespace sspc::io::laz {
namespace {

// Symbols of the version 2 multiplier model: 0..499 multiples, 500 the
// cap, 501..510 negative multiples, then unchanged, a full new time, and
// switches to one of the three other sequences.
constexpr std::int32_t kMulti = 500;
constexpr std::int32_t kMultiMinus = -10;
constexpr std::uint32_t kMultiUnchanged = kMulti - kMultiMinus + 1;  // 511
constexpr std::uint32_t kMultiCodeFull = kMulti - kMultiMinus + 2;   // 512
constexpr std::uint32_t kMultiTotal = kMulti - kMultiMinus + 6;      // 516

std::int32_t wrap_mul(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) * static_cast<std::uint32_t>(b));
}
std::int64_t wrap_add64(std::int64_t a, std::int64_t b) {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) + static_cast<std::uint64_t>(b));
}
std::int64_t wrap_sub64(std::int64_t a, std::int64_t b) {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) - static_cast<std::uint64_t>(b));
}
bool fits_i32(std::int64_t v) {
  return v >= std::numeric_limits<std::int32_t>::min() && v <= std::numeric_limits<std::int32_t>::max();
}

class GpsTime11V2 final : public PointwiseItemCodec {
 public:
  GpsTime11V2() : multi_(kMultiTotal), zero_diff_(6), time_(32, 9) {}

  void init(const std::uint8_t* first) override {
    multi_.reset();
    zero_diff_.reset();
    time_.reset();
    last_ = next_ = 0;
    last_time_.fill(0);
    last_diff_.fill(0);
    extreme_.fill(0);
    last_time_[0] = load_le<std::int64_t>(first);
  }

  void decode(ArithmeticDecoder& in, std::uint8_t* item) override {
    // A switch to another sequence codes the point again from there; at
    // most three switches can follow each other before a time is coded,
    // but a corrupt stream could ask for more, so the loop is bounded.
    for (int hops = 0;; ++hops) {
      if (hops > 4) break;
      if (last_diff_[last_] == 0) {
        const std::uint32_t multi = in.decode_symbol(zero_diff_);
        if (multi == 1) {
          last_diff_[last_] = time_.decode(in, 0, 0);
          last_time_[last_] = wrap_add64(last_time_[last_], last_diff_[last_]);
          extreme_[last_] = 0;
        } else if (multi == 2) {
          full_time(in);
        } else if (multi > 2) {
          last_ = (last_ + multi - 2) & 3;
          continue;
        }
      } else {
        const std::uint32_t multi = in.decode_symbol(multi_);
        if (multi == 1) {
          last_time_[last_] = wrap_add64(last_time_[last_], time_.decode(in, last_diff_[last_], 1));
          extreme_[last_] = 0;
        } else if (multi < kMultiUnchanged) {
          std::int32_t diff;
          if (multi == 0) {
            diff = time_.decode(in, 0, 7);
            count_extreme(diff);
          } else if (multi < static_cast<std::uint32_t>(kMulti)) {
            const std::int32_t m = static_cast<std::int32_t>(multi);
            diff = time_.decode(in, wrap_mul(m, last_diff_[last_]), multi < 10 ? 2 : 3);
          } else if (multi == static_cast<std::uint32_t>(kMulti)) {
            diff = time_.decode(in, wrap_mul(kMulti, last_diff_[last_]), 4);
            count_extreme(diff);
          } else {
            const std::int32_t m = kMulti - static_cast<std::int32_t>(multi);
            if (m > kMultiMinus) {
              diff = time_.decode(in, wrap_mul(m, last_diff_[last_]), 5);
            } else {
              diff = time_.decode(in, wrap_mul(kMultiMinus, last_diff_[last_]), 6);
              count_extreme(diff);
            }
          }
          last_time_[last_] = wrap_add64(last_time_[last_], diff);
        } else if (multi == kMultiCodeFull) {
          full_time(in);
        } else if (multi > kMultiCodeFull) {
          last_ = (last_ + multi - kMultiCodeFull) & 3;
          continue;
        }
      }
      break;
    }
    store_le<std::int64_t>(item, last_time_[last_]);
  }

  void encode(ArithmeticEncoder& out, const std::uint8_t* item) override {
    const std::int64_t t = load_le<std::int64_t>(item);
    for (int hops = 0; hops < 2; ++hops) {
      if (last_diff_[last_] == 0) {
        if (t == last_time_[last_]) {
          out.encode_symbol(zero_diff_, 0);
          return;
        }
        const std::int64_t diff64 = wrap_sub64(t, last_time_[last_]);
        if (fits_i32(diff64)) {
          const auto diff = static_cast<std::int32_t>(diff64);
          out.encode_symbol(zero_diff_, 1);
          time_.encode(out, 0, diff, 0);
          last_diff_[last_] = diff;
          extreme_[last_] = 0;
        } else {
          const int other = other_sequence(t);
          if (other > 0 && hops == 0) {
            out.encode_symbol(zero_diff_, static_cast<std::uint32_t>(other + 2));
            last_ = (last_ + static_cast<unsigned>(other)) & 3;
            continue;
          }
          out.encode_symbol(zero_diff_, 2);
          encode_full_time(out, t);
        }
        last_time_[last_] = t;
        return;
      }
      if (t == last_time_[last_]) {
        out.encode_symbol(multi_, kMultiUnchanged);
        return;
      }
      const std::int64_t diff64 = wrap_sub64(t, last_time_[last_]);
      if (fits_i32(diff64)) {
        const auto diff = static_cast<std::int32_t>(diff64);
        const std::int32_t multi = quantize(static_cast<float>(diff) / static_cast<float>(last_diff_[last_]));
        if (multi == 1) {
          out.encode_symbol(multi_, 1);
          time_.encode(out, last_diff_[last_], diff, 1);
          extreme_[last_] = 0;
        } else if (multi > 0) {
          if (multi < kMulti) {
            out.encode_symbol(multi_, static_cast<std::uint32_t>(multi));
            time_.encode(out, wrap_mul(multi, last_diff_[last_]), diff, multi < 10 ? 2 : 3);
          } else {
            out.encode_symbol(multi_, static_cast<std::uint32_t>(kMulti));
            time_.encode(out, wrap_mul(kMulti, last_diff_[last_]), diff, 4);
            count_extreme(diff);
          }
        } else if (multi < 0) {
          if (multi > kMultiMinus) {
            out.encode_symbol(multi_, static_cast<std::uint32_t>(kMulti - multi));
            time_.encode(out, wrap_mul(multi, last_diff_[last_]), diff, 5);
          } else {
            out.encode_symbol(multi_, static_cast<std::uint32_t>(kMulti - kMultiMinus));
            time_.encode(out, wrap_mul(kMultiMinus, last_diff_[last_]), diff, 6);
            count_extreme(diff);
          }
        } else {
          out.encode_symbol(multi_, 0);
          time_.encode(out, 0, diff, 7);
          count_extreme(diff);
        }
      } else {
        const int other = other_sequence(t);
        if (other > 0 && hops == 0) {
          out.encode_symbol(multi_, kMultiCodeFull + static_cast<std::uint32_t>(other));
          last_ = (last_ + static_cast<unsigned>(other)) & 3;
          continue;
        }
        out.encode_symbol(multi_, kMultiCodeFull);
        encode_full_time(out, t);
      }
      last_time_[last_] = t;
      return;
    }
  }

 private:
  // LASzip's rounding of the multiplier (half away from zero), clamped so
  // a huge ratio cannot overflow the conversion.
  static std::int32_t quantize(float f) {
    if (!(f > -1e9f && f < 1e9f)) return f > 0 ? 1000000000 : -1000000000;
    return f >= 0 ? static_cast<std::int32_t>(f + 0.5f) : static_cast<std::int32_t>(f - 0.5f);
  }

  // The first of the three other sequences whose time is within 32 bits
  // of t (1..3), or 0.
  int other_sequence(std::int64_t t) const {
    for (unsigned i = 1; i < 4; ++i) {
      if (fits_i32(wrap_sub64(t, last_time_[(last_ + i) & 3]))) return static_cast<int>(i);
    }
    return 0;
  }

  void count_extreme(std::int32_t diff) {
    if (++extreme_[last_] > 3) {
      last_diff_[last_] = diff;
      extreme_[last_] = 0;
    }
  }

  // A new sequence: the high 32 bits predicted by the current one's, the
  // low 32 raw.
  void full_time(ArithmeticDecoder& in) {
    next_ = (next_ + 1) & 3;
    const std::int32_t high =
        time_.decode(in, static_cast<std::int32_t>(static_cast<std::uint64_t>(last_time_[last_]) >> 32), 8);
    const std::uint64_t low = in.read_int();
    last_time_[next_] = static_cast<std::int64_t>((static_cast<std::uint64_t>(static_cast<std::uint32_t>(high)) << 32) | low);
    last_ = next_;
    last_diff_[last_] = 0;
    extreme_[last_] = 0;
  }

  void encode_full_time(ArithmeticEncoder& out, std::int64_t t) {
    time_.encode(out, static_cast<std::int32_t>(static_cast<std::uint64_t>(last_time_[last_]) >> 32),
                 static_cast<std::int32_t>(static_cast<std::uint64_t>(t) >> 32), 8);
    out.write_int(static_cast<std::uint32_t>(t));
    next_ = (next_ + 1) & 3;
    last_ = next_;
    last_diff_[last_] = 0;
    extreme_[last_] = 0;
  }

  ArithmeticSymbolModel multi_, zero_diff_;
  IntegerCoder time_;
  unsigned last_ = 0, next_ = 0;
  std::array<std::int64_t, 4> last_time_{};
  std::array<std::int32_t, 4> last_diff_{};
  std::array<std::int32_t, 4> extreme_{};
};

class GpsTime11V1 final : public PointwiseItemCodec {
 public:
  GpsTime11V1() : multi_(kMultiMax), zero_diff_(3), time_(32, 6) {}

  void init(const std::uint8_t* first) override {
    multi_.reset();
    zero_diff_.reset();
    time_.reset();
    last_diff_ = 0;
    extreme_ = 0;
    last_time_ = load_le<std::int64_t>(first);
  }

  void decode(ArithmeticDecoder& in, std::uint8_t* item) override {
    if (last_diff_ == 0) {
      const std::uint32_t multi = in.decode_symbol(zero_diff_);
      if (multi == 1) {
        last_diff_ = time_.decode(in, 0, 0);
        last_time_ = wrap_add64(last_time_, last_diff_);
      } else if (multi == 2) {
        last_time_ = static_cast<std::int64_t>(in.read_int64());
      }
    } else {
      const std::uint32_t multi = in.decode_symbol(multi_);
      if (multi < kMultiMax - 2) {
        std::int32_t diff;
        const auto m = static_cast<std::int32_t>(multi);
        if (multi == 1) {
          diff = time_.decode(in, last_diff_, 1);
          last_diff_ = diff;
          extreme_ = 0;
        } else if (multi == 0) {
          diff = time_.decode(in, last_diff_ / 4, 2);
          count_extreme(diff);
        } else if (multi < 10) {
          diff = time_.decode(in, wrap_mul(m, last_diff_), 3);
        } else if (multi < 50) {
          diff = time_.decode(in, wrap_mul(m, last_diff_), 4);
        } else {
          diff = time_.decode(in, wrap_mul(m, last_diff_), 5);
          if (multi == kMultiMax - 3) count_extreme(diff);
        }
        last_time_ = wrap_add64(last_time_, diff);
      } else if (multi < kMultiMax - 1) {
        last_time_ = static_cast<std::int64_t>(in.read_int64());
      }
    }
    store_le<std::int64_t>(item, last_time_);
  }

  void encode(ArithmeticEncoder&, const std::uint8_t*) override {
    throw Error(ErrorCode::Internal, "laz: GPSTIME11 version 1 is decoded only");
  }

 private:
  static constexpr std::uint32_t kMultiMax = 512;
  void count_extreme(std::int32_t diff) {
    if (++extreme_ > 3) {
      last_diff_ = diff;
      extreme_ = 0;
    }
  }

  ArithmeticSymbolModel multi_, zero_diff_;
  IntegerCoder time_;
  std::int64_t last_time_ = 0;
  std::int32_t last_diff_ = 0, extreme_ = 0;
};

}  // namespace

std::unique_ptr<PointwiseItemCodec> make_gpstime11_v1() { return std::make_unique<GpsTime11V1>(); }
std::unique_ptr<PointwiseItemCodec> make_gpstime11_v2() { return std::make_unique<GpsTime11V2>(); }

}  // namespace sspc::io::laz
