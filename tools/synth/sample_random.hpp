#pragma once
// Randomness for the synthetic scans. Every number comes from splitmix64 and
// is mapped to uniform and normal deviates here, never through std::
// distributions, whose output differs between standard libraries: the same
// seed must give the same cloud on every machine. Per-sample streams are
// keyed by (seed, row, col), so any sample can be recomputed on its own and a
// scan can be walked in any block size without carrying generator state.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "tools/synth/portable_math.hpp"

namespace sspc::tools {

// The splitmix64 finalizer: a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Key of one stream: distinct purposes use distinct salts so the holes of a
// scan are unrelated to, say, its jitter.
constexpr std::uint64_t stream_key(std::uint64_t seed, std::uint64_t salt) {
  return mix64(seed ^ mix64(salt + 0x9E3779B97F4A7C15ull));
}

constexpr std::uint64_t sample_key(std::uint64_t key, std::uint64_t row, std::uint64_t col) {
  return mix64(mix64(key ^ mix64(row + 0x632BE59BD9B4E019ull)) ^ col);
}

class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t state) : state_(state) {}

  constexpr std::uint64_t next_u64() {
    state_ += 0x9E3779B97F4A7C15ull;
    return mix64(state_);
  }

  // Uniform in [0, 1), 53 random bits.
  constexpr double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  // Uniform in [lo, hi).
  constexpr double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Standard normal deviate by Box-Muller; one of the pair is used, which
  // keeps each draw a fixed number of steps of the stream.
  double normal() {
    const double u1 = static_cast<double>((next_u64() >> 11) + 1) * 0x1.0p-53;
    const double u2 = uniform();
    return std::sqrt(-2.0 * portable_log(u1)) * portable_cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace sspc::tools
