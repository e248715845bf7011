sspc_add_test(sspc_metrics_tests
  SOURCES
    normal_estimator_test.cpp
    cloud_metrics_oracle_test.cpp
    cloud_metrics_analytic_test.cpp
    json_writer_test.cpp
    spatial_order_test.cpp
  LIBS sspc::engine_metrics sspc::tools)

# Timing of compare_clouds on large synthetic clouds; run by hand.
add_executable(sspc_metrics_bench metrics_bench.cpp)
target_link_libraries(sspc_metrics_bench PRIVATE sspc::engine_metrics sspc_warnings)

# `sspc compare` end to end.
sspc_add_test(sspc_metrics_compare_tests
  SOURCES
    compare_command_test.cpp
    real_scan_test.cpp
  LIBS sspc::tools)
