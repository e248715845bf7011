add_subdirectory(synth)

# The `sspc` command line: one file per subcommand.
add_library(sspc_tools_common STATIC
  json_writer.cpp
  output_guard.cpp
)
target_include_directories(sspc_tools_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_tools_common PUBLIC sspc::error PRIVATE sspc_warnings)

add_executable(sspc
  main.cpp
  compress_command.cpp
  decompress_command.cpp
  compare_command.cpp
  info_command.cpp
  synth_command.cpp
  demo_command.cpp
)
target_link_libraries(sspc PRIVATE sspc::streaming sspc::io sspc::engine
  sspc::engine_metrics sspc::synth sspc_tools_common CLI11::CLI11 sspc_warnings)
