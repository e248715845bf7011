# Google Benchmark timings of each engine stage of one tile.
add_executable(sspc_micro_bench tile_pipeline.cpp stage_benchmarks.cpp lattice_benchmarks.cpp)
target_link_libraries(sspc_micro_bench
  PRIVATE sspc::engine sspc::engine_metrics sspc_lattice_sets sspc::synth sspc::error benchmark::benchmark sspc_warnings)
