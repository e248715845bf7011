sspc_add_test(sspc_coding_tests
  SOURCES
    byte_stream_test.cpp
    range_coder_test.cpp
    integer_models_test.cpp
    efficiency_test.cpp
    zstd_stream_test.cpp
    lattice_point_coder_test.cpp
    logistic_mixer_test.cpp
  LIBS sspc::engine_coding zstd::libzstd_shared)

# Throughput and adaptation figures, run by hand; not part of the test suite.
add_executable(sspc_coding_speed EXCLUDE_FROM_ALL coding_speed.cpp)
target_link_libraries(sspc_coding_speed PRIVATE sspc::engine_coding sspc_warnings)
