// sspc_micro_bench: each engine stage of one tile timed alone on a generated
// relief scan (default 1 M points, --points=N to change), single threaded.
// Every stage reports seconds per million input points (s_per_Mpt) and what
// it reached: seeds, residual RMS, bytes, points out. The lattice point
// coder runs on a surface of the same number of cells
// (bench/micro/lattice_benchmarks.cpp).
//
//   build/bench/micro/sspc_micro_bench --benchmark_out=micro.json --benchmark_out_format=json
#include <cmath>
#include <cstdio>
#include <memory>
#include <string_view>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/micro/lattice_benchmarks.hpp"
#include "bench/micro/tile_pipeline.hpp"
#include "engine/codec/tile_decoder.hpp"
#include "engine/codec/tile_streams.hpp"
#include "engine/geometry/seed_selector.hpp"
#include "engine/metrics/cloud_metrics.hpp"
#include "error/error.hpp"
#include "tools/synth/point_count.hpp"
#include "tools/synth/range_scan.hpp"

namespace sspc::bench {

namespace {

using benchmark::Counter;

void per_million_points(benchmark::State& state, const TilePipeline& p) {
  state.counters["s_per_Mpt"] =
      Counter(static_cast<double>(p.points()) / 1e6, Counter::kIsIterationInvariantRate | Counter::kInvert);
  state.counters["points"] = static_cast<double>(p.points());
}

void seed_selection(benchmark::State& state, TilePipeline& p) {
  const engine::SeedSelector selector(p.params().radius, p.params().min_neighbors);
  std::size_t seeds = 0;
  for (auto _ : state) seeds = selector.select(p.xyz(), p.grid()).seeds.size();
  per_million_points(state, p);
  state.counters["seeds"] = static_cast<double>(seeds);
}

void patch_building(benchmark::State& state, TilePipeline& p) {
  const std::size_t seeds = p.encoder().seed_count();
  for (auto _ : state) p.encoder().build_patches(0, seeds);
  per_million_points(state, p);
  state.counters["patches"] = static_cast<double>(seeds);
}

// Residual per height sample, in the weighted domain, over `codes` signals.
double rms_per_sample(const std::vector<double>& residual_sq, Eigen::Index samples) {
  double sum = 0;
  for (double r : residual_sq) sum += r;
  return std::sqrt(sum / (static_cast<double>(samples) * static_cast<double>(residual_sq.size())));
}

void omp(benchmark::State& state, TilePipeline& p) {
  const engine::OmpOptions options = p.omp_options();
  std::vector<engine::SparseCode> codes;
  std::vector<double> residual_sq;
  engine::OmpWorkspace workspace;
  for (auto _ : state) p.omp().encode_columns(p.all_signals(), options, codes, residual_sq, workspace);
  per_million_points(state, p);
  state.counters["patches"] = static_cast<double>(codes.size());
  state.counters["residual_rms"] = rms_per_sample(residual_sq, p.all_signals().rows());
  state.counters["target_rms"] = p.params().omp_error;
}

void ksvd_iteration(benchmark::State& state, TilePipeline& p) {
  const engine::KsvdOptions options = p.ksvd_options(1);
  double rms = 0;
  for (auto _ : state) rms = engine::learn_dictionary(p.training_signals(), options, &p.initial_atoms()).rms;
  per_million_points(state, p);
  state.counters["training_patches"] = static_cast<double>(p.training_signals().cols());
  state.counters["residual_rms"] = rms;
}

void entropy_coding(benchmark::State& state, TilePipeline& p) {
  std::size_t bytes = 0;
  for (auto _ : state) bytes = p.encoder().finish().payload.size();
  per_million_points(state, p);
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["bpp"] = 8.0 * static_cast<double>(bytes) / static_cast<double>(p.points());
}

engine::TileDecoder make_decoder(const TilePipeline& p) {
  return engine::TileDecoder(p.params(), p.dictionary(), p.tile().payload, "micro-bench tile");
}

// Stream parsing (range decoding) and patch rebuilding as D x.
void decoding(benchmark::State& state, TilePipeline& p) {
  std::size_t seeds = 0;
  for (auto _ : state) {
    engine::TileDecoder decoder = make_decoder(p);
    decoder.rebuild_patches(0, decoder.seed_count());
    seeds = decoder.seed_count();
  }
  per_million_points(state, p);
  state.counters["patches"] = static_cast<double>(seeds);
}

// The surface sampler: ownership and blending of overlapping patches. The
// D2 error of its output against the input is measured once, after timing.
void consolidation(benchmark::State& state, TilePipeline& p) {
  engine::TileDecoder decoder = make_decoder(p);
  decoder.rebuild_patches(0, decoder.seed_count());
  std::vector<double> xyz;
  for (auto _ : state) {
    xyz.clear();
    decoder.prepare_sampling();
    for (std::size_t i = 0; i < decoder.seed_count(); ++i) decoder.sample(i, xyz);
  }
  per_million_points(state, p);
  state.counters["points_out"] = static_cast<double>(xyz.size() / 3);
  state.counters["d2_rmse"] = engine::compare_clouds(p.xyz(), xyz).d2_rmse;
}

// Takes --points=N (K, M suffixes) out of argv; the rest is Google Benchmark's.
std::uint64_t take_point_count(int& argc, char** argv) {
  constexpr std::string_view kFlag = "--points=";
  std::uint64_t points = 1000000;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.starts_with(kFlag))
      points = tools::parse_point_count(arg.substr(kFlag.size()), tools::kMaxScanPoints);
    else
      argv[kept++] = argv[i];
  }
  argc = kept;
  return points;
}

}  // namespace

}  // namespace sspc::bench

int main(int argc, char** argv) {
  using namespace sspc::bench;
  std::uint64_t points = 0;
  try {
    points = take_point_count(argc, argv);
  } catch (const sspc::Error& e) {
    std::fprintf(stderr, "sspc_micro_bench: --points: %s\n", e.what());
    return 2;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  std::fprintf(stderr, "sspc_micro_bench: running one tile of %llu relief points through the stages\n",
               static_cast<unsigned long long>(points));
  // Built on first use, so that a filter leaving only the lattice coder
  // does not pay for a whole tile.
  std::unique_ptr<TilePipeline> pipeline;
  const auto tile = [&]() -> TilePipeline& {
    if (!pipeline) pipeline = std::make_unique<TilePipeline>(points);
    return *pipeline;
  };
  const struct {
    const char* name;
    void (*run)(benchmark::State&, TilePipeline&);
  } stages[] = {{"seed_selection", seed_selection}, {"patch_building", patch_building},
                {"omp", omp},                       {"ksvd_iteration", ksvd_iteration},
                {"entropy_coding", entropy_coding}, {"decoding", decoding},
                {"consolidation", consolidation}};
  for (const auto& stage : stages)
    benchmark::RegisterBenchmark(stage.name, [&tile, run = stage.run](benchmark::State& s) { run(s, tile()); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  register_lattice_benchmarks(points);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
