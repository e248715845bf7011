// Throughput of the range coder and the models, and the compression cost
// of the bit model's adaptation, on synthetic sources. Run by hand:
//   sspc_coding_speed [decisions, default 50000000]
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "engine/coding/integer_models.hpp"
#include "engine/coding/range_coder.hpp"
#include "test_random.hpp"

using sspc::engine::BitModel;
using sspc::engine::RangeDecoder;
using sspc::engine::RangeEncoder;
using sspc::engine::UnsignedIntModel;
using sspc::test::SplitMix64;

namespace {

// Both process CPU time and wall time: on a shared machine the wall time
// also counts the other processes' turns.
struct Stopwatch {
  std::clock_t cpu = std::clock();
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
};

struct Elapsed {
  double cpu_s;
  double wall_s;
};

Elapsed elapsed(const Stopwatch& start) {
  return {static_cast<double>(std::clock() - start.cpu) / CLOCKS_PER_SEC,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start.wall).count()};
}

void print_rate(const char* what, std::size_t n, const Elapsed& e, const char* unit) {
  std::printf("  %s %.1f M %s/s cpu (%.1f wall)\n", what, n / e.cpu_s / 1e6, unit,
              n / e.wall_s / 1e6);
}

// Bits from 16 contexts with probabilities spread over (0, 1), the way a
// codec's contexts would be: some nearly certain, some close to a coin.
std::vector<std::uint8_t> context_bits(std::size_t n, std::vector<std::uint8_t>& contexts) {
  SplitMix64 rng(1);
  double p_one[16];
  for (int c = 0; c < 16; ++c) p_one[c] = (c + 0.5) / 16.0;
  std::vector<std::uint8_t> bits(n);
  contexts.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    contexts[i] = static_cast<std::uint8_t>(rng.next() & 15);
    bits[i] = rng.bernoulli(p_one[contexts[i]]) ? 1 : 0;
  }
  return bits;
}

void bench_binary(std::size_t n) {
  std::vector<std::uint8_t> contexts;
  const auto bits = context_bits(n, contexts);
  double entropy = 0;
  for (int c = 0; c < 16; ++c) entropy += sspc::test::binary_entropy((c + 0.5) / 16.0) / 16.0;

  RangeEncoder enc;
  BitModel models[16];
  Stopwatch start;
  for (std::size_t i = 0; i < n; ++i) enc.encode(bits[i] != 0, models[contexts[i]]);
  const auto bytes = enc.finish();
  const Elapsed encode_t = elapsed(start);

  RangeDecoder dec(bytes, "bench");
  BitModel dmodels[16];
  std::size_t mismatches = 0;
  start = Stopwatch{};
  for (std::size_t i = 0; i < n; ++i) mismatches += dec.decode(dmodels[contexts[i]]) != (bits[i] != 0);
  const Elapsed decode_t = elapsed(start);

  std::printf("binary decisions (16 contexts): %zu, %.4f bits/decision (entropy %.4f)\n",
              n, bytes.size() * 8.0 / n, entropy);
  print_rate("encode", n, encode_t, "decisions");
  print_rate("decode", n, decode_t, "decisions");
  std::printf("  mismatches %zu, exact end %d\n", mismatches, dec.at_exact_end() ? 1 : 0);
}

void bench_integers(std::size_t n) {
  SplitMix64 rng(2);
  std::vector<std::uint32_t> values(n);
  for (auto& v : values) v = static_cast<std::uint32_t>(rng.geometric(0.95));
  RangeEncoder enc;
  UnsignedIntModel model;
  Stopwatch start;
  for (auto v : values) model.encode(enc, v);
  const auto bytes = enc.finish();
  const Elapsed encode_t = elapsed(start);
  RangeDecoder dec(bytes, "bench");
  UnsignedIntModel dmodel;
  std::uint64_t sum = 0;
  start = Stopwatch{};
  for (std::size_t i = 0; i < n; ++i) sum += dmodel.decode(dec);
  const Elapsed decode_t = elapsed(start);
  std::printf("unsigned integers (geometric, mean 19): %zu, %.3f bits/value (checksum %llu)\n",
              n, bytes.size() * 8.0 / n, static_cast<unsigned long long>(sum));
  print_rate("encode", n, encode_t, "values");
  print_rate("decode", n, decode_t, "values");
}

void bench_raw(std::size_t n) {
  SplitMix64 rng(3);
  std::vector<std::uint32_t> values(n);
  for (auto& v : values) v = static_cast<std::uint32_t>(rng.next()) >> 20;
  RangeEncoder enc;
  Stopwatch start;
  for (auto v : values) enc.encode_raw_bits(v, 12);
  const auto bytes = enc.finish();
  const Elapsed encode_t = elapsed(start);
  RangeDecoder dec(bytes, "bench");
  std::uint64_t sum = 0;
  start = Stopwatch{};
  for (std::size_t i = 0; i < n; ++i) sum += dec.decode_raw_bits(12);
  const Elapsed decode_t = elapsed(start);
  std::printf("raw 12-bit fields: %zu (checksum %llu)\n", n, static_cast<unsigned long long>(sum));
  print_rate("encode", n, encode_t, "fields");
  print_rate("decode", n, decode_t, "fields");
}

// Ideal code length of the model's predictions, relative to the source.
double model_cost(const std::vector<std::uint8_t>& bits) {
  BitModel model;
  double cost = 0;
  for (auto b : bits) {
    const double p_zero = model.p_zero() / 65536.0;
    cost -= std::log2(b ? 1.0 - p_zero : p_zero);
    model.update(b != 0);
  }
  return cost;
}

void report_adaptation() {
  std::printf("adaptation cost of BitModel (excess over the source entropy):\n");
  for (double p : {0.01, 0.05, 0.2, 0.5}) {
    SplitMix64 rng(4);
    std::vector<std::uint8_t> bits(1000000);
    for (auto& b : bits) b = rng.bernoulli(p) ? 1 : 0;
    const double h = bits.size() * sspc::test::binary_entropy(p);
    std::printf("  stationary p = %.2f: %+.2f %%\n", p, 100.0 * (model_cost(bits) / h - 1.0));
  }
  for (std::size_t length : {64, 256, 1024}) {
    SplitMix64 rng(5);
    double excess = 0;
    constexpr int kTrials = 4000;
    for (int t = 0; t < kTrials; ++t) {
      const double p = rng.uniform();
      std::vector<std::uint8_t> bits(length);
      for (auto& b : bits) b = rng.bernoulli(p) ? 1 : 0;
      excess += model_cost(bits) - length * sspc::test::binary_entropy(p);
    }
    std::printf("  fresh context, %4zu bits of a random p: %+.4f bits/decision\n", length,
                excess / (kTrials * static_cast<double>(length)));
  }
  for (std::size_t period : {256, 4096}) {
    SplitMix64 rng(6);
    std::vector<std::uint8_t> bits(2000000);
    double h = 0, p = 0;
    for (std::size_t i = 0; i < bits.size(); ++i) {
      if (i % period == 0) p = rng.uniform();
      bits[i] = rng.bernoulli(p) ? 1 : 0;
      h += sspc::test::binary_entropy(p);
    }
    std::printf("  p redrawn every %4zu bits: %+.4f bits/decision\n", period,
                (model_cost(bits) - h) / bits.size());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 50000000;
  bench_binary(n);
  bench_integers(n / 10);
  bench_raw(n / 10);
  report_adaptation();
  return 0;
}
