#pragma once
// Integer and symbol models on top of the binary range coder. Each model
// holds only its adaptive bits, so it is cheap to construct and copy; a
// caller picks contexts by keeping arrays of models. encode() and decode()
// of a model mirror each other: the decoder must call the same models in the
// same order as the encoder.
#include <array>
#include <cstdint>
#include <vector>

#include "engine/coding/bit_model.hpp"
#include "engine/coding/range_coder.hpp"

namespace sspc::engine {

// Symbols of `bits` bits (0 to 16), coded most significant bit first, each
// bit conditioned on the bits above it: 2^bits - 1 adaptive decisions.
class BitTreeModel {
 public:
  static constexpr int kMaxBits = 16;

  explicit BitTreeModel(int bits);

  int bits() const { return bits_; }
  void encode(RangeEncoder& encoder, std::uint32_t symbol);
  std::uint32_t decode(RangeDecoder& decoder);

 private:
  int bits_;
  std::vector<BitModel> nodes_;  // heap order, node 1 is the root
};

// Unsigned 32-bit integers, Elias-gamma style: the bit length (0 to 32)
// through an adaptive bit tree, then the bits below the leading one. The top
// two of those are adaptive per length (they carry the slope of the
// distribution inside a length class), the rest are raw.
class UnsignedIntModel {
 public:
  void encode(RangeEncoder& encoder, std::uint32_t value);
  std::uint32_t decode(RangeDecoder& decoder);

 private:
  static constexpr int kLengthBits = 6;
  static constexpr int kMaxLength = 32;
  static constexpr int kAdaptiveMantissaBits = 2;

  void encode_length(RangeEncoder& encoder, int length);
  int decode_length(RangeDecoder& decoder);

  std::array<BitModel, 1u << kLengthBits> length_tree_{};
  // Per length: node 0 for the first mantissa bit, 1 + that bit for the second.
  std::array<std::array<BitModel, 3>, kMaxLength + 1> mantissa_{};
};

// Signed integers in [-2^32, 2^32]: a zero flag, a sign bit, then
// |value| - 1 through an UnsignedIntModel.
class SignedIntModel {
 public:
  static constexpr std::int64_t kMaxMagnitude = std::int64_t{1} << 32;

  void encode(RangeEncoder& encoder, std::int64_t value);
  std::int64_t decode(RangeDecoder& decoder);

 private:
  BitModel zero_;
  BitModel negative_;
  UnsignedIntModel magnitude_minus_one_;
};

// Symbols of an alphabet of 1 to 4096 entries through a bit tree of
// ceil(log2 n) bits; a decoded symbol outside the alphabet is Corrupted.
class SymbolModel {
 public:
  static constexpr std::uint32_t kMaxAlphabet = 4096;

  explicit SymbolModel(std::uint32_t alphabet_size);

  std::uint32_t alphabet_size() const { return alphabet_size_; }
  void encode(RangeEncoder& encoder, std::uint32_t symbol);
  std::uint32_t decode(RangeDecoder& decoder);

 private:
  std::uint32_t alphabet_size_;
  BitTreeModel tree_;
};

}  // namespace sspc::engine
