#pragma once
// Prediction residuals that recur exactly: GPS time counts pulses of a
// clock, so the gap to a neighbour's time (the previous pulse, the previous
// scan line) takes a few values again and again, each too wide for a
// magnitude model to code cheaply. A move-to-front table of the last
// kTableSize distinct residuals turns a recurring one into its rank.
//
// Coded per residual: a "recurs" bit (context: whether the previous one
// recurred); then its rank in the table (kRankBits-bit adaptive tree), or,
// for a new one, the residual through the ResidualModel of the caller's
// context. Either way the residual moves to the front of the table (a new
// one pushes the last out when it is full). A rank at or past the table's
// size is Corrupted.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/coding/residual_model.hpp"
#include "engine/coding/bit_model.hpp"
#include "engine/coding/integer_models.hpp"
#include "engine/coding/range_coder.hpp"

namespace sspc::engine {

class RecurringResiduals {
 public:
  static constexpr int kRankBits = 7;
  static constexpr std::size_t kTableSize = std::size_t{1} << kRankBits;

  // contexts: how many ResidualModel contexts the caller uses for new values.
  explicit RecurringResiduals(std::size_t contexts);

  void encode(RangeEncoder& encoder, std::int64_t residual, std::size_t context);
  std::int64_t decode(RangeDecoder& decoder, std::size_t context);

 private:
  void move_to_front(std::size_t rank);
  void push_front(std::int64_t residual);

  std::vector<std::int64_t> table_;  // most recent first
  std::array<BitModel, 2> recurs_{};
  int previous_recurred_ = 0;
  BitTreeModel rank_{kRankBits};
  std::vector<ResidualModel> fresh_;
};

}  // namespace sspc::engine
