#pragma once
// Prediction residuals that recur exactly: GPS time counts pulses of a
// clock, so the gap to a neighbour's time (the previous pulse, the previous
// scan line) takes a few values again and again, each too wide for a
// magnitude model to code cheaply. A move-to-front table of the last
// kTableSize distinct residuals turns a recurring one into its rank.
//
// Coded per residual: a "recurs" bit; then its rank in the table (kRankBits-bit adaptive tree in the
// context of the two previous residuals' ranks, each 0, 1, 2, 3 or more, or
// new, the context of the bit too), or,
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
  // A rank's class: 0, 1, 2, 3 or more, or a new residual (kNew). The two
  // last ones are the context of the next bit and rank: a clock's gaps
  // come in patterns, and a pattern repeats ranks.
  static constexpr std::size_t kRankClasses = 5;
  static constexpr std::size_t kNew = kRankClasses - 1;

  void move_to_front(std::size_t rank);
  void push_front(std::int64_t residual);
  std::size_t rank_context() const { return last_class_ * kRankClasses + before_class_; }
  void remember(std::size_t klass) {
    before_class_ = last_class_;
    last_class_ = klass;
  }

  std::vector<std::int64_t> table_;  // most recent first
  std::size_t last_class_ = kNew, before_class_ = kNew;
  std::array<BitModel, kRankClasses * kRankClasses> recurs_{};
  std::vector<BitTreeModel> rank_ = std::vector<BitTreeModel>(kRankClasses * kRankClasses, BitTreeModel(kRankBits));
  std::vector<ResidualModel> fresh_;
};

}  // namespace sspc::engine
