#pragma once
// Combines a few probability estimates of one binary decision into one, as
// a weighted sum in the log-odds domain whose weights follow the gradient of
// the coding cost (the mixer of PAQ-style coders). Estimates and the result
// are P(bit = 1) at 12 bits; log-odds are fixed point with 8 fractional bits
// over [-8, 8]. Encoder and decoder must call mix() and update() in the
// same order.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace sspc::engine {

class LogisticMixer {
 public:
  static constexpr int kInputs = 6;
  static constexpr int kProbabilityBits = 12;
  static constexpr int kBias = 256;  // a constant input of log-odds 1

  // `weight_sets` independent weight vectors; the caller picks one per
  // decision. The last input should be the constant kBias.
  explicit LogisticMixer(int weight_sets);

  static int stretch(std::uint32_t p_one) { return kTables.stretch[p_one]; }

  // P(bit = 1) in [1, 4095] from the log-odds inputs, with weight set `set`.
  std::uint32_t mix(const std::array<int, kInputs>& inputs, int set) {
    inputs_ = inputs;
    set_ = set;
    const std::array<std::int32_t, kInputs>& w = weights_[static_cast<std::size_t>(set)];
    std::int64_t dot = 0;
    for (int j = 0; j < kInputs; ++j) dot += std::int64_t{w[j]} * inputs[j];
    const int x = static_cast<int>(dot >> kWeightBits);
    mixed_ = kTables.squash[static_cast<std::size_t>(std::clamp(x, -kStretchLimit, kStretchLimit) + kStretchLimit)];
    return mixed_;
  }

  // After the decision mixed last: moves the weights against the error.
  void update(bool bit) {
    const int error = (static_cast<int>(bit) << kProbabilityBits) - static_cast<int>(mixed_);
    std::array<std::int32_t, kInputs>& w = weights_[static_cast<std::size_t>(set_)];
    // Bounded, so that no stream, however long or hostile, can overflow a
    // weight (rounding down drifts them by up to 1 per decision); real
    // streams keep them within a few times 1.0 = 2^16.
    for (int j = 0; j < kInputs; ++j)
      w[j] = std::clamp(w[j] + ((inputs_[j] * error) >> kLearningShift), -kMaxWeight, kMaxWeight);
  }

 private:
  static constexpr int kStretchLimit = 2047;
  static constexpr int kWeightBits = 16;
  static constexpr int kLearningShift = 12;
  static constexpr std::int32_t kMaxWeight = std::int32_t{1} << 24;

  struct Tables {
    std::array<std::int16_t, 1u << kProbabilityBits> stretch{};
    std::array<std::uint16_t, 2 * kStretchLimit + 1> squash{};
  };
  static Tables make_tables();
  static std::array<std::int32_t, kInputs> initial_weights();
  static const Tables kTables;

  std::vector<std::array<std::int32_t, kInputs>> weights_;
  std::array<int, kInputs> inputs_{};
  int set_ = 0;
  std::uint32_t mixed_ = 1u << (kProbabilityBits - 1);
};

}  // namespace sspc::engine
