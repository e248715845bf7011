#include "engine/coding/integer_models.hpp"

#include <bit>
#include <string>

#include "error/error.hpp"

namespace sspc::engine {
namespace {

int checked_tree_bits(int bits) {
  if (bits < 0 || bits > BitTreeModel::kMaxBits) {
    throw Error(ErrorCode::InvalidArgument,
                "bit tree model: " + std::to_string(bits) +
                    " bits, expected 0 to " +
                    std::to_string(BitTreeModel::kMaxBits));
  }
  return bits;
}

std::uint32_t checked_alphabet(std::uint32_t size) {
  if (size < 1 || size > SymbolModel::kMaxAlphabet) {
    throw Error(ErrorCode::InvalidArgument,
                "symbol model: alphabet of " + std::to_string(size) +
                    " symbols, expected 1 to " +
                    std::to_string(SymbolModel::kMaxAlphabet));
  }
  return size;
}

int bits_for_alphabet(std::uint32_t size) {
  return static_cast<int>(std::bit_width(size - 1));
}

}  // namespace

BitTreeModel::BitTreeModel(int bits)
    : bits_(checked_tree_bits(bits)), nodes_(std::size_t{1} << bits_) {}

void BitTreeModel::encode(RangeEncoder& encoder, std::uint32_t symbol) {
  if ((symbol >> bits_) != 0) {
    throw Error(ErrorCode::InvalidArgument,
                "bit tree model: symbol " + std::to_string(symbol) +
                    " does not fit in " + std::to_string(bits_) + " bits");
  }
  std::uint32_t node = 1;
  for (int i = bits_ - 1; i >= 0; --i) {
    const bool bit = (symbol >> i) & 1u;
    encoder.encode(bit, nodes_[node]);
    node = (node << 1) | static_cast<std::uint32_t>(bit);
  }
}

std::uint32_t BitTreeModel::decode(RangeDecoder& decoder) {
  std::uint32_t node = 1;
  for (int i = 0; i < bits_; ++i) {
    node = (node << 1) | static_cast<std::uint32_t>(decoder.decode(nodes_[node]));
  }
  return node - (std::uint32_t{1} << bits_);
}

void UnsignedIntModel::encode_length(RangeEncoder& encoder, int length) {
  std::uint32_t node = 1;
  for (int i = kLengthBits - 1; i >= 0; --i) {
    const bool bit = (length >> i) & 1;
    encoder.encode(bit, length_tree_[node]);
    node = (node << 1) | static_cast<std::uint32_t>(bit);
  }
}

int UnsignedIntModel::decode_length(RangeDecoder& decoder) {
  std::uint32_t node = 1;
  for (int i = 0; i < kLengthBits; ++i) {
    node = (node << 1) |
           static_cast<std::uint32_t>(decoder.decode(length_tree_[node]));
  }
  const int length = static_cast<int>(node - (1u << kLengthBits));
  if (length > kMaxLength) {
    decoder.fail("integer bit length " + std::to_string(length) +
                 " is over 32");
  }
  return length;
}

void UnsignedIntModel::encode(RangeEncoder& encoder, std::uint32_t value) {
  const int length = std::bit_width(value);
  encode_length(encoder, length);
  if (length < 2) return;  // 0 and 1 are fully given by their length
  const int mantissa_bits = length - 1;
  const int adaptive_bits = std::min(mantissa_bits, kAdaptiveMantissaBits);
  const int raw_bits = mantissa_bits - adaptive_bits;
  auto& models = mantissa_[length];
  const bool first = (value >> (mantissa_bits - 1)) & 1u;
  encoder.encode(first, models[0]);
  if (adaptive_bits == 2) {
    const bool second = (value >> (mantissa_bits - 2)) & 1u;
    encoder.encode(second, models[1 + static_cast<int>(first)]);
  }
  encoder.encode_raw_bits(value & ((std::uint64_t{1} << raw_bits) - 1), raw_bits);
}

std::uint32_t UnsignedIntModel::decode(RangeDecoder& decoder) {
  const int length = decode_length(decoder);
  if (length < 2) return static_cast<std::uint32_t>(length);
  const int mantissa_bits = length - 1;
  const int adaptive_bits = std::min(mantissa_bits, kAdaptiveMantissaBits);
  const int raw_bits = mantissa_bits - adaptive_bits;
  auto& models = mantissa_[length];
  std::uint64_t value = 2u | static_cast<std::uint64_t>(decoder.decode(models[0]));
  if (adaptive_bits == 2) {
    const bool first = value & 1u;
    value = (value << 1) |
            static_cast<std::uint64_t>(decoder.decode(models[1 + static_cast<int>(first)]));
  }
  value = (value << raw_bits) | decoder.decode_raw_bits(raw_bits);
  return static_cast<std::uint32_t>(value);
}

void SignedIntModel::encode(RangeEncoder& encoder, std::int64_t value) {
  if (value < -kMaxMagnitude || value > kMaxMagnitude) {
    throw Error(ErrorCode::InvalidArgument,
                "signed integer model: " + std::to_string(value) +
                    " is outside [-2^32, 2^32]");
  }
  encoder.encode(value == 0, zero_);
  if (value == 0) return;
  encoder.encode(value < 0, negative_);
  const std::int64_t magnitude = value < 0 ? -value : value;
  magnitude_minus_one_.encode(encoder, static_cast<std::uint32_t>(magnitude - 1));
}

std::int64_t SignedIntModel::decode(RangeDecoder& decoder) {
  if (decoder.decode(zero_)) return 0;
  const bool negative = decoder.decode(negative_);
  const std::int64_t magnitude =
      std::int64_t{magnitude_minus_one_.decode(decoder)} + 1;
  return negative ? -magnitude : magnitude;
}

SymbolModel::SymbolModel(std::uint32_t alphabet_size)
    : alphabet_size_(checked_alphabet(alphabet_size)),
      tree_(bits_for_alphabet(alphabet_size)) {}

void SymbolModel::encode(RangeEncoder& encoder, std::uint32_t symbol) {
  if (symbol >= alphabet_size_) {
    throw Error(ErrorCode::InvalidArgument,
                "symbol model: symbol " + std::to_string(symbol) +
                    " outside an alphabet of " + std::to_string(alphabet_size_));
  }
  tree_.encode(encoder, symbol);
}

std::uint32_t SymbolModel::decode(RangeDecoder& decoder) {
  const std::uint32_t symbol = tree_.decode(decoder);
  if (symbol >= alphabet_size_) {
    decoder.fail("symbol " + std::to_string(symbol) +
                 " outside an alphabet of " + std::to_string(alphabet_size_));
  }
  return symbol;
}

}  // namespace sspc::engine
