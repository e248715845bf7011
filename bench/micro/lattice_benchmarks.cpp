#include "bench/micro/lattice_benchmarks.hpp"

#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "bench/lattice/lattice_sets.hpp"
#include "engine/coding/lattice_point_coder.hpp"
#include "engine/coding/range_coder.hpp"

namespace sspc::bench {
namespace {

using benchmark::Counter;

void per_million_cells(benchmark::State& state, const LatticeSet& set, std::size_t bytes) {
  const auto cells = static_cast<double>(set.cells.size());
  state.counters["s_per_Mpt"] = Counter(cells / 1e6, Counter::kIsIterationInvariantRate | Counter::kInvert);
  state.counters["points"] = cells;
  state.counters["bits_per_point"] = 8.0 * static_cast<double>(bytes) / cells;
}

std::vector<std::uint8_t> encoded(const LatticeSet& set) {
  engine::RangeEncoder encoder;
  engine::encode_lattice_points(encoder, set.cells, set.depth);
  return encoder.finish();
}

void lattice_encoding(benchmark::State& state, const LatticeSet& set) {
  std::size_t bytes = 0;
  for (auto _ : state) bytes = encoded(set).size();
  per_million_cells(state, set, bytes);
}

void lattice_decoding(benchmark::State& state, const LatticeSet& set) {
  const std::vector<std::uint8_t> bytes = encoded(set);
  for (auto _ : state) {
    engine::RangeDecoder decoder(bytes, "micro-bench lattice");
    benchmark::DoNotOptimize(engine::decode_lattice_points(decoder, set.cells.size(), set.depth));
  }
  per_million_cells(state, set, bytes.size());
}

}  // namespace

void register_lattice_benchmarks(std::uint64_t points) {
  // Shared by both benchmarks, built on first use.
  auto surface = std::make_shared<std::unique_ptr<LatticeSet>>();
  const auto cells = [surface, points]() -> const LatticeSet& {
    if (!*surface) *surface = std::make_unique<LatticeSet>(height_field_cells(points));
    return **surface;
  };
  benchmark::RegisterBenchmark("lattice_encoding", [cells](benchmark::State& s) { lattice_encoding(s, cells()); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("lattice_decoding", [cells](benchmark::State& s) { lattice_decoding(s, cells()); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

}  // namespace sspc::bench
