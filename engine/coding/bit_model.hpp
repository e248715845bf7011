#pragma once
// Adaptive probability of one binary decision, shared by the range encoder
// and decoder (both must update it identically).
//
// Two estimators of P(bit = 0) at 16-bit precision, adapting with shifts 6
// and 7, are averaged. Among the shift pairs measured (4..6 with 6..8, and
// single shifts 4..7) this one had the lowest cost on stationary sources
// (+1.5 % over the entropy at p = 0.05), on short fresh contexts and on slow
// drift, at the price of a slower recovery when the statistics jump every
// few hundred decisions. During the first 63 updates both shifts are capped
// by ceil(log2(n + 2)), so a new context learns at roughly a 1/n rate
// instead of creeping from 1/2: the per-tile streams are short and this
// warm-up is where most of their adaptation loss sits.
// tests/coding/coding_speed.cpp reports these costs.
#include <algorithm>
#include <bit>
#include <cstdint>

namespace sspc::engine {

class BitModel {
 public:
  static constexpr int kProbabilityBits = 16;
  static constexpr int kFastShift = 6;
  static constexpr int kSlowShift = 7;

  // P(bit = 0) scaled by 2^16, always within [1, 65535].
  std::uint32_t p_zero() const {
    return (std::uint32_t{fast_} + std::uint32_t{slow_}) >> 1;
  }

  void update(bool bit) {
    // Past the warm-up, the shifts are constants: most updates, at half the
    // instructions of a shift by a variable.
    if (seen_ >= kWarmUpEnd) {
      fast_ = adapted(fast_, bit, kFastShift);
      slow_ = adapted(slow_, bit, kSlowShift);
      return;
    }
    const int warm_up = std::bit_width(std::uint32_t{seen_} + 1u);
    const int fast_shift = std::min(warm_up, kFastShift);
    const int slow_shift = std::min(warm_up, kSlowShift);
    fast_ = adapted(fast_, bit, fast_shift);
    slow_ = adapted(slow_, bit, slow_shift);
    ++seen_;
  }

 private:
  static constexpr std::uint32_t kOne = 1u << kProbabilityBits;
  // bit_width(kWarmUpEnd + 1) == kSlowShift: past it the shifts are fixed.
  static constexpr std::uint16_t kWarmUpEnd = (1u << (kSlowShift - 1)) - 1;

  static std::uint16_t adapted(std::uint32_t p, bool bit, int shift) {
    const std::uint32_t after_one = p - (p >> shift);
    const std::uint32_t after_zero = p + ((kOne - p) >> shift);
    return static_cast<std::uint16_t>(bit ? after_one : after_zero);
  }

  // Both stay within [1, 65535]: a shift of at least 1 never reaches 0 or 2^16.
  std::uint16_t fast_ = kOne / 2;
  std::uint16_t slow_ = kOne / 2;
  // Not a byte: a store to a byte may alias anything, so the coders would
  // reload their state from memory after every update.
  std::uint16_t seen_ = 0;
};

}  // namespace sspc::engine
