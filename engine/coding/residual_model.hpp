#pragma once
// Signed 64-bit prediction residuals on the adaptive range coder. The
// engine's SignedIntModel stops at 2^32, which GPS time quantised at 1e-5 s
// passes between two flight lines; this model covers |value| < 2^63.
//
// Coded as: a zero flag; a sign; the bit length L (1 to 63) of |value|
// through a 6-bit adaptive tree (L - 1); then the L - 1 bits below the
// leading one, the top two adaptive per length (they carry the slope of the
// distribution inside a length class), the rest raw.
#include <array>
#include <cstdint>

#include "engine/coding/bit_model.hpp"
#include "engine/coding/range_coder.hpp"

namespace sspc::engine {

class ResidualModel {
 public:
  static constexpr int kMaxLength = 63;

  // |value| <= 2^63 - 1 (INT64_MIN is InvalidArgument).
  void encode(RangeEncoder& encoder, std::int64_t value);
  // A length field past 63 is Corrupted (through decoder.fail).
  std::int64_t decode(RangeDecoder& decoder);

 private:
  static constexpr int kLengthBits = 6;
  static constexpr int kAdaptiveMantissaBits = 2;

  BitModel zero_;
  BitModel negative_;
  std::array<BitModel, 1u << kLengthBits> length_tree_{};
  // Per length: node 0 for the first mantissa bit, 1 + that bit for the second.
  std::array<std::array<BitModel, 3>, kMaxLength + 1> mantissa_{};
};

}  // namespace sspc::engine
