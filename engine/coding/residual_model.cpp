#include "engine/coding/residual_model.hpp"

#include <bit>
#include <limits>
#include <string>

#include "error/error.hpp"

namespace sspc::engine {

void ResidualModel::encode(RangeEncoder& encoder, std::int64_t value) {
  encoder.encode(value != 0, zero_);
  if (value == 0) return;
  if (value == std::numeric_limits<std::int64_t>::min()) {
    throw Error(ErrorCode::InvalidArgument, "attribute residual model: residual -2^63");
  }
  encoder.encode(value < 0, negative_);
  const std::uint64_t magnitude = static_cast<std::uint64_t>(value < 0 ? -value : value);
  const int length = std::bit_width(magnitude);  // 1..63
  std::uint32_t node = 1;
  for (int i = kLengthBits - 1; i >= 0; --i) {
    const bool bit = ((length - 1) >> i) & 1;
    encoder.encode(bit, length_tree_[node]);
    node = (node << 1) | static_cast<std::uint32_t>(bit);
  }
  int below = length - 1;
  auto& mantissa = mantissa_[static_cast<std::size_t>(length)];
  std::uint32_t m_node = 0;
  for (int k = 0; k < kAdaptiveMantissaBits && below > 0; ++k) {
    --below;
    const bool bit = (magnitude >> below) & 1u;
    encoder.encode(bit, mantissa[m_node]);
    m_node = 1 + static_cast<std::uint32_t>(bit);
  }
  if (below > 0) encoder.encode_raw_bits(magnitude & ((std::uint64_t{1} << below) - 1), below);
}

std::int64_t ResidualModel::decode(RangeDecoder& decoder) {
  if (!decoder.decode(zero_)) return 0;
  const bool negative = decoder.decode(negative_);
  // Each level's decision waits on the one above it. Both children's
  // probabilities are read while the parent's bit is decoded, and the bit
  // picks one: the next decision does not also wait on a load from an
  // address the bit gives.
  std::uint32_t node = 1;
  std::uint32_t p_zero = length_tree_[1].p_zero();
  for (int i = 0; i < kLengthBits - 1; ++i) {
    const std::uint32_t p_left = length_tree_[2 * node].p_zero(), p_right = length_tree_[2 * node + 1].p_zero();
    const bool bit = decoder.decode(p_zero);
    length_tree_[node].update(bit);
    node = (node << 1) | static_cast<std::uint32_t>(bit);
    p_zero = bit ? p_right : p_left;
  }
  const bool last = decoder.decode(p_zero);
  length_tree_[node].update(last);
  node = (node << 1) | static_cast<std::uint32_t>(last);
  const int length = static_cast<int>(node - (1u << kLengthBits)) + 1;
  if (length > kMaxLength) decoder.fail("residual bit length " + std::to_string(length) + " is over 63");
  std::uint64_t magnitude = 1;
  int below = length - 1;
  auto& mantissa = mantissa_[static_cast<std::size_t>(length)];
  std::uint32_t m_node = 0;
  for (int k = 0; k < kAdaptiveMantissaBits && below > 0; ++k) {
    --below;
    const bool bit = decoder.decode(mantissa[m_node]);
    magnitude = (magnitude << 1) | static_cast<std::uint64_t>(bit);
    m_node = 1 + static_cast<std::uint32_t>(bit);
  }
  if (below > 0) magnitude = (magnitude << below) | decoder.decode_raw_bits(below);
  const auto v = static_cast<std::int64_t>(magnitude);
  return negative ? -v : v;
}

}  // namespace sspc::engine
