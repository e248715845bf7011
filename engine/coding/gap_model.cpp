#include "engine/coding/gap_model.hpp"

#include <algorithm>
#include <bit>
#include <string>

#include "error/error.hpp"

namespace sspc::engine {

void GapModel::encode(RangeEncoder& encoder, std::uint64_t gap) {
  const int length = std::bit_width(gap);
  if (length > kMaxLength) {
    throw Error(ErrorCode::InvalidArgument, "gap model: gap of 64 bits");
  }
  length_.encode(encoder, static_cast<std::uint32_t>(length));
  if (length <= 1) return;
  int below = length - 1;  // bits below the leading one still to code
  const int adaptive = std::min(below, kAdaptiveMantissaBits);
  std::uint32_t node = 1;
  for (int k = 0; k < adaptive; ++k, --below) {
    const bool bit = (gap >> (below - 1)) & 1u;
    encoder.encode(bit, mantissa_[length][node]);
    node = 2 * node + static_cast<std::uint32_t>(bit);
  }
  encoder.encode_raw_bits(gap & ((std::uint64_t{1} << below) - 1), below);
}

std::uint64_t GapModel::decode(RangeDecoder& decoder, const char* what) {
  const int length = static_cast<int>(length_.decode(decoder));
  if (length > kMaxLength) {
    decoder.fail(std::string(what) + " gap longer than 63 bits");
  }
  if (length <= 1) return static_cast<std::uint64_t>(length);
  std::uint64_t gap = 1;
  int below = length - 1;
  const int adaptive = std::min(below, kAdaptiveMantissaBits);
  std::uint32_t node = 1;
  for (int k = 0; k < adaptive; ++k, --below) {
    const bool bit = decoder.decode(mantissa_[length][node]);
    gap = gap << 1 | static_cast<std::uint64_t>(bit);
    node = 2 * node + static_cast<std::uint32_t>(bit);
  }
  return gap << below | decoder.decode_raw_bits(below);
}

}  // namespace sspc::engine
