// WAVEPACKET13 version 1: the 29-byte wave packet descriptor of point
// formats 4 and 5 (descriptor index u8, data offset u64, packet size u32,
// return point location f32, x(t), y(t), z(t) f32). The offset is coded
// as "same", "right after the last packet", a 32-bit delta or raw; the
// float fields as integers from their bit patterns. Decoded only: sspc
// writes no wave packets.
#include <array>
#include <cstring>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/laz/laz_integer_coder.hpp"
#include "io/laz/laz_pointwise_items.hpp"

namespace sspc::io::laz {
namespace {

class WavePacket13V1 final : public PointwiseItemCodec {
 public:
  WavePacket13V1()
      : packet_index_(256),
        offset_diff_{ArithmeticSymbolModel(4), ArithmeticSymbolModel(4), ArithmeticSymbolModel(4),
                     ArithmeticSymbolModel(4)},
        offset_(32), packet_size_(32), return_point_(32), xyz_(32, 3) {}

  void init(const std::uint8_t* first) override {
    packet_index_.reset();
    for (auto& m : offset_diff_) m.reset();
    offset_.reset();
    packet_size_.reset();
    return_point_.reset();
    xyz_.reset();
    last_diff_ = 0;
    last_sym_ = 0;
    std::memcpy(last_.data(), first + 1, last_.size());
  }

  void decode(ArithmeticDecoder& in, std::uint8_t* item) override {
    item[0] = static_cast<std::uint8_t>(in.decode_symbol(packet_index_));
    const std::uint64_t last_offset = load_le<std::uint64_t>(last_.data());
    const std::uint32_t last_size = load_le<std::uint32_t>(last_.data() + 8);
    last_sym_ = in.decode_symbol(offset_diff_[last_sym_]);
    std::uint64_t offset;
    if (last_sym_ == 0) {
      offset = last_offset;
    } else if (last_sym_ == 1) {
      offset = last_offset + last_size;
    } else if (last_sym_ == 2) {
      last_diff_ = offset_.decode(in, last_diff_);
      offset = last_offset + static_cast<std::uint64_t>(static_cast<std::int64_t>(last_diff_));
    } else {
      offset = in.read_int64();
    }
    std::array<std::uint8_t, 28> now{};
    store_le<std::uint64_t>(now.data(), offset);
    store_le<std::int32_t>(now.data() + 8, packet_size_.decode(in, static_cast<std::int32_t>(last_size)));
    store_le<std::int32_t>(now.data() + 12, return_point_.decode(in, field(12)));
    for (std::uint32_t i = 0; i < 3; ++i) {
      store_le<std::int32_t>(now.data() + 16 + 4 * i, xyz_.decode(in, field(16 + 4 * i), i));
    }
    last_ = now;
    std::memcpy(item + 1, now.data(), now.size());
  }

  void encode(ArithmeticEncoder&, const std::uint8_t*) override {
    throw Error(ErrorCode::Internal, "laz: WAVEPACKET13 is decoded only");
  }

 private:
  std::int32_t field(std::size_t at) const { return load_le<std::int32_t>(last_.data() + at); }

  ArithmeticSymbolModel packet_index_;
  std::array<ArithmeticSymbolModel, 4> offset_diff_;
  IntegerCoder offset_, packet_size_, return_point_, xyz_;
  std::int32_t last_diff_ = 0;
  std::uint32_t last_sym_ = 0;
  std::array<std::uint8_t, 28> last_{};  // the descriptor after its index byte
};

}  // namespace

std::unique_ptr<PointwiseItemCodec> make_wavepacket13_v1() { return std::make_unique<WavePacket13V1>(); }

}  // namespace sspc::io::laz
