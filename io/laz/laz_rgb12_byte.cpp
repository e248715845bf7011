// RGB12 (u16 red, green, blue) and BYTE (extra bytes). RGB version 2
// codes which bytes changed, then red's low and high bytes as deltas and
// green and blue as corrections of red's delta (colour channels move
// together); version 1 codes each changed byte from its previous value.
// BYTE codes each byte as a delta from its previous value, version 2 with
// one symbol model per byte, version 1 with an integer coder context per
// byte.
#include <algorithm>
#include <array>
#include <cstring>
#include <vector>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/laz/laz_integer_coder.hpp"
#include "io/laz/laz_pointwise_items.hpp"

namespace sspc::io::laz {
namespace {

struct Rgb {
  std::uint16_t r = 0, g = 0, b = 0;
  void load(const std::uint8_t* p) {
    r = load_le<std::uint16_t>(p);
    g = load_le<std::uint16_t>(p + 2);
    b = load_le<std::uint16_t>(p + 4);
  }
  void store(std::uint8_t* p) const {
    store_le<std::uint16_t>(p, r);
    store_le<std::uint16_t>(p + 2, g);
    store_le<std::uint16_t>(p + 4, b);
  }
};

std::uint8_t clamp_byte(int v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); }
int lo(std::uint16_t v) { return v & 0xFF; }
int hi(std::uint16_t v) { return v >> 8; }

class Rgb12V2 final : public PointwiseItemCodec {
 public:
  Rgb12V2()
      : byte_used_(128),
        diff_{ArithmeticSymbolModel(256), ArithmeticSymbolModel(256), ArithmeticSymbolModel(256),
              ArithmeticSymbolModel(256), ArithmeticSymbolModel(256), ArithmeticSymbolModel(256)} {}

  void init(const std::uint8_t* first) override {
    byte_used_.reset();
    for (auto& m : diff_) m.reset();
    last_.load(first);
  }

  void decode(ArithmeticDecoder& in, std::uint8_t* item) override {
    const std::uint32_t sym = in.decode_symbol(byte_used_);
    Rgb c;
    c.r = (sym & 1u) ? static_cast<std::uint16_t>((in.decode_symbol(diff_[0]) + lo(last_.r)) & 0xFF)
                     : static_cast<std::uint16_t>(lo(last_.r));
    c.r |= (sym & 2u) ? static_cast<std::uint16_t>(((in.decode_symbol(diff_[1]) + hi(last_.r)) & 0xFF) << 8)
                      : static_cast<std::uint16_t>(last_.r & 0xFF00);
    if (sym & 64u) {
      int diff = lo(c.r) - lo(last_.r);
      c.g = (sym & 4u) ? static_cast<std::uint16_t>((in.decode_symbol(diff_[2]) + clamp_byte(diff + lo(last_.g))) & 0xFF)
                       : static_cast<std::uint16_t>(lo(last_.g));
      if (sym & 16u) {
        const std::uint32_t corr = in.decode_symbol(diff_[4]);
        diff = (diff + lo(c.g) - lo(last_.g)) / 2;
        c.b = static_cast<std::uint16_t>((corr + clamp_byte(diff + lo(last_.b))) & 0xFF);
      } else {
        c.b = static_cast<std::uint16_t>(lo(last_.b));
      }
      diff = hi(c.r) - hi(last_.r);
      if (sym & 8u) {
        const std::uint32_t corr = in.decode_symbol(diff_[3]);
        c.g |= static_cast<std::uint16_t>(((corr + clamp_byte(diff + hi(last_.g))) & 0xFF) << 8);
      } else {
        c.g |= last_.g & 0xFF00;
      }
      if (sym & 32u) {
        const std::uint32_t corr = in.decode_symbol(diff_[5]);
        diff = (diff + hi(c.g) - hi(last_.g)) / 2;
        c.b |= static_cast<std::uint16_t>(((corr + clamp_byte(diff + hi(last_.b))) & 0xFF) << 8);
      } else {
        c.b |= last_.b & 0xFF00;
      }
    } else {
      c.g = c.b = c.r;
    }
    last_ = c;
    c.store(item);
  }

  void encode(ArithmeticEncoder& out, const std::uint8_t* item) override {
    Rgb c;
    c.load(item);
    const auto differs = [](std::uint16_t a, std::uint16_t b, std::uint16_t mask) {
      return ((a ^ b) & mask) != 0 ? 1u : 0u;
    };
    const std::uint32_t sym =
        differs(last_.r, c.r, 0x00FF) | (differs(last_.r, c.r, 0xFF00) << 1) |
        (differs(last_.g, c.g, 0x00FF) << 2) | (differs(last_.g, c.g, 0xFF00) << 3) |
        (differs(last_.b, c.b, 0x00FF) << 4) | (differs(last_.b, c.b, 0xFF00) << 5) |
        ((differs(c.r, c.g, 0x00FF) | differs(c.r, c.b, 0x00FF) | differs(c.r, c.g, 0xFF00) |
          differs(c.r, c.b, 0xFF00))
         << 6);
    out.encode_symbol(byte_used_, sym);
    int diff_l = 0, diff_h = 0;
    if (sym & 1u) {
      diff_l = lo(c.r) - lo(last_.r);
      out.encode_symbol(diff_[0], static_cast<std::uint8_t>(diff_l));
    }
    if (sym & 2u) {
      diff_h = hi(c.r) - hi(last_.r);
      out.encode_symbol(diff_[1], static_cast<std::uint8_t>(diff_h));
    }
    if (sym & 64u) {
      if (sym & 4u) {
        out.encode_symbol(diff_[2], static_cast<std::uint8_t>(lo(c.g) - clamp_byte(diff_l + lo(last_.g))));
      }
      if (sym & 16u) {
        diff_l = (diff_l + lo(c.g) - lo(last_.g)) / 2;
        out.encode_symbol(diff_[4], static_cast<std::uint8_t>(lo(c.b) - clamp_byte(diff_l + lo(last_.b))));
      }
      if (sym & 8u) {
        out.encode_symbol(diff_[3], static_cast<std::uint8_t>(hi(c.g) - clamp_byte(diff_h + hi(last_.g))));
      }
      if (sym & 32u) {
        diff_h = (diff_h + hi(c.g) - hi(last_.g)) / 2;
        out.encode_symbol(diff_[5], static_cast<std::uint8_t>(hi(c.b) - clamp_byte(diff_h + hi(last_.b))));
      }
    }
    last_ = c;
  }

 private:
  ArithmeticSymbolModel byte_used_;
  std::array<ArithmeticSymbolModel, 6> diff_;
  Rgb last_;
};

class Rgb12V1 final : public PointwiseItemCodec {
 public:
  Rgb12V1() : byte_used_(64), rgb_(8, 6) {}

  void init(const std::uint8_t* first) override {
    byte_used_.reset();
    rgb_.reset();
    std::memcpy(last_.data(), first, 6);
  }

  void decode(ArithmeticDecoder& in, std::uint8_t* item) override {
    const std::uint32_t sym = in.decode_symbol(byte_used_);
    // Byte i of the item: low and high bytes of r, g, b in file order.
    for (std::uint32_t i = 0; i < 6; ++i) {
      if (sym & (1u << i)) last_[i] = static_cast<std::uint8_t>(rgb_.decode(in, last_[i], i));
    }
    std::memcpy(item, last_.data(), 6);
  }

  void encode(ArithmeticEncoder&, const std::uint8_t*) override {
    throw Error(ErrorCode::Internal, "laz: RGB12 version 1 is decoded only");
  }

 private:
  ArithmeticSymbolModel byte_used_;
  IntegerCoder rgb_;
  std::array<std::uint8_t, 6> last_{};
};

class ByteV2 final : public PointwiseItemCodec {
 public:
  explicit ByteV2(std::uint16_t size) : last_(size) {
    models_.reserve(size);
    for (std::uint16_t i = 0; i < size; ++i) models_.emplace_back(256);
  }

  void init(const std::uint8_t* first) override {
    for (auto& m : models_) m.reset();
    std::memcpy(last_.data(), first, last_.size());
  }

  void decode(ArithmeticDecoder& in, std::uint8_t* item) override {
    for (std::size_t i = 0; i < last_.size(); ++i) {
      last_[i] = static_cast<std::uint8_t>(last_[i] + in.decode_symbol(models_[i]));
    }
    std::memcpy(item, last_.data(), last_.size());
  }

  void encode(ArithmeticEncoder& out, const std::uint8_t* item) override {
    for (std::size_t i = 0; i < last_.size(); ++i) {
      out.encode_symbol(models_[i], static_cast<std::uint8_t>(item[i] - last_[i]));
    }
    std::memcpy(last_.data(), item, last_.size());
  }

 private:
  std::vector<ArithmeticSymbolModel> models_;
  std::vector<std::uint8_t> last_;
};

class ByteV1 final : public PointwiseItemCodec {
 public:
  explicit ByteV1(std::uint16_t size) : coder_(8, size), last_(size) {}

  void init(const std::uint8_t* first) override {
    coder_.reset();
    std::memcpy(last_.data(), first, last_.size());
  }

  void decode(ArithmeticDecoder& in, std::uint8_t* item) override {
    for (std::size_t i = 0; i < last_.size(); ++i) {
      last_[i] = static_cast<std::uint8_t>(coder_.decode(in, last_[i], static_cast<std::uint32_t>(i)));
    }
    std::memcpy(item, last_.data(), last_.size());
  }

  void encode(ArithmeticEncoder&, const std::uint8_t*) override {
    throw Error(ErrorCode::Internal, "laz: BYTE version 1 is decoded only");
  }

 private:
  IntegerCoder coder_;
  std::vector<std::uint8_t> last_;
};

}  // namespace

std::unique_ptr<PointwiseItemCodec> make_rgb12_v1() { return std::make_unique<Rgb12V1>(); }
std::unique_ptr<PointwiseItemCodec> make_rgb12_v2() { return std::make_unique<Rgb12V2>(); }
std::unique_ptr<PointwiseItemCodec> make_byte_v1(std::uint16_t size) { return std::make_unique<ByteV1>(size); }
std::unique_ptr<PointwiseItemCodec> make_byte_v2(std::uint16_t size) { return std::make_unique<ByteV2>(size); }

}  // namespace sspc::io::laz
