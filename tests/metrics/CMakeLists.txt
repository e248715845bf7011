sspc_add_test(sspc_metrics_tests
  SOURCES
    normal_estimator_test.cpp
    cloud_metrics_oracle_test.cpp
    cloud_metrics_analytic_test.cpp
    json_writer_test.cpp
    spatial_order_test.cpp
    ${PROJECT_SOURCE_DIR}/tools/json_writer.cpp
  LIBS sspc::engine_metrics)

# The compare subcommand, compiled on its own so it is known to build before
# the `sspc` executable exists.
add_library(sspc_tools_compare STATIC ${PROJECT_SOURCE_DIR}/tools/compare_command.cpp)
target_link_libraries(sspc_tools_compare
  PUBLIC sspc::engine_metrics CLI11::CLI11
  PRIVATE sspc_warnings)
if(TARGET sspc::io)
  target_link_libraries(sspc_tools_compare PUBLIC sspc::io)
endif()

# Timing of compare_clouds on large synthetic clouds; run by hand.
add_executable(sspc_metrics_bench metrics_bench.cpp)
target_link_libraries(sspc_metrics_bench PRIVATE sspc::engine_metrics sspc_warnings)

# `sspc compare` end to end, once the PLY reader it reads through exists.
if(TARGET sspc::io)
  sspc_add_test(sspc_metrics_compare_tests
    SOURCES
      compare_command_test.cpp
      real_scan_test.cpp
      ${PROJECT_SOURCE_DIR}/tools/json_writer.cpp
    LIBS sspc_tools_compare)
endif()
