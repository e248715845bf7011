#pragma once
// Gaps between strictly increasing codes of up to 63 bits (Morton codes of
// cells): the bit length L of the gap through an adaptive 7-bit tree, then
// for L >= 2 the (up to) two bits below the leading one, adaptive per length
// and tree node (they carry the slope of the distribution inside a length
// class), then the remaining L - 3 bits raw. docs/format.md pins this layout
// for the seeds stream.
#include <array>
#include <cstdint>

#include "engine/coding/bit_model.hpp"
#include "engine/coding/integer_models.hpp"
#include "engine/coding/range_coder.hpp"

namespace sspc::engine {

class GapModel {
 public:
  static constexpr int kMaxLength = 63;

  // gap < 2^63.
  void encode(RangeEncoder& encoder, std::uint64_t gap);
  // Fails on a length over 63 bits; `what` names the coded values ("seed").
  std::uint64_t decode(RangeDecoder& decoder, const char* what);

 private:
  static constexpr int kAdaptiveMantissaBits = 2;

  BitTreeModel length_{7};
  // Per length: tree node 1 for the first bit below the leading one, 2 + that
  // bit for the second (index 0 unused).
  std::array<std::array<BitModel, 4>, kMaxLength + 2> mantissa_{};
};

}  // namespace sspc::engine
