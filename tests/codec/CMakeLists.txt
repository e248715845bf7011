sspc_add_test(sspc_codec_tests
  SOURCES
    tile_streams_test.cpp
    seed_lattice_test.cpp
    dictionary_codec_test.cpp
    dictionary_fits_test.cpp
    dictionary_precision_test.cpp
    dictionary_size_test.cpp
    coefficient_quantizer_test.cpp
    codec_parameters_test.cpp
    radius_growth_test.cpp
    analytic_atoms_test.cpp
    round_trip_test.cpp
    real_scan_test.cpp
    bad_input_test.cpp
    surface_sampler_test.cpp
    tile_codec_test.cpp
    tile_header_test.cpp
    corpus_replay_test.cpp
    normal_predictor_test.cpp
    seed_separation_test.cpp
    sensor_sweep_test.cpp
    direct_stream_test.cpp
    direct_fill_test.cpp
    kept_points_test.cpp
    lattice_thinning_test.cpp
    density_balance_test.cpp
  LIBS sspc::engine sspc::io sspc::streaming sspc::engine_metrics)
# The sensor locator, on synthetic LiDAR frames carried into world coordinates.
sspc_add_test(sspc_sensor_locator_tests
  SOURCES sensor_locator_test.cpp
  LIBS sspc::engine sspc::synth)

target_compile_definitions(sspc_codec_tests PRIVATE
  SSPC_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/tests/fuzz/corpus")

# Regenerates the tile-decoder seed corpus (not a test: run by hand when the
# tile format changes, see its header).
add_executable(tile_corpus_writer ${PROJECT_SOURCE_DIR}/tests/fuzz/tile_corpus_writer.cpp)
target_include_directories(tile_corpus_writer PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tile_corpus_writer PRIVATE sspc::engine sspc_warnings)
