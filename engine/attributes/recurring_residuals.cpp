#include "engine/attributes/recurring_residuals.hpp"

#include <algorithm>

namespace sspc::engine {

RecurringResiduals::RecurringResiduals(std::size_t contexts) : fresh_(contexts) { table_.reserve(kTableSize); }

void RecurringResiduals::move_to_front(std::size_t rank) {
  std::rotate(table_.begin(), table_.begin() + static_cast<std::ptrdiff_t>(rank),
              table_.begin() + static_cast<std::ptrdiff_t>(rank) + 1);
}

void RecurringResiduals::push_front(std::int64_t residual) {
  if (table_.size() == kTableSize) table_.pop_back();
  table_.insert(table_.begin(), residual);
}

void RecurringResiduals::encode(RangeEncoder& encoder, std::int64_t residual, std::size_t context) {
  const auto at = std::find(table_.begin(), table_.end(), residual);
  const bool recurs = at != table_.end();
  encoder.encode(recurs, recurs_[rank_context()]);
  if (recurs) {
    const auto rank = static_cast<std::size_t>(at - table_.begin());
    rank_[rank_context()].encode(encoder, static_cast<std::uint32_t>(rank));
    remember(std::min(rank, kNew - 1));
    move_to_front(rank);
    return;
  }
  fresh_[context].encode(encoder, residual);
  remember(kNew);
  push_front(residual);
}

std::int64_t RecurringResiduals::decode(RangeDecoder& decoder, std::size_t context) {
  const bool recurs = decoder.decode(recurs_[rank_context()]);
  if (recurs) {
    const std::size_t rank = rank_[rank_context()].decode(decoder);
    if (rank >= table_.size()) decoder.fail("recurring residual of rank " + std::to_string(rank) + " in a table of " +
                                            std::to_string(table_.size()));
    const std::int64_t residual = table_[rank];
    remember(std::min(rank, kNew - 1));
    move_to_front(rank);
    return residual;
  }
  const std::int64_t residual = fresh_[context].decode(decoder);
  remember(kNew);
  push_front(residual);
  return residual;
}

}  // namespace sspc::engine
