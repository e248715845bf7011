# The synth subcommand, compiled on its own so it is known to build before
# the `sspc` executable exists.
add_library(sspc_tools_synth_command STATIC ${PROJECT_SOURCE_DIR}/tools/synth_command.cpp)
target_link_libraries(sspc_tools_synth_command
  PUBLIC sspc::synth sspc::io sspc::error CLI11::CLI11
  PRIVATE sspc_warnings)

sspc_add_test(sspc_synth_tests
  SOURCES
    portable_math_test.cpp
    range_scan_test.cpp
    relief_scene_test.cpp
    relief_scan_test.cpp
    point_count_test.cpp
    synth_command_test.cpp
  LIBS sspc::synth sspc_tools_synth_command)

sspc_add_test(sspc_city_tests
  SOURCES
    city_scan_test.cpp
    city_synth_command_test.cpp
  LIBS sspc::synth sspc_tools_synth_command)
