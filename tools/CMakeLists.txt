add_subdirectory(synth)

# The `sspc` subcommands, one file each, as a library the executable and the
# command tests share.
add_library(sspc_tools STATIC
  json_writer.cpp
  output_guard.cpp
  output_names.cpp
  input_spool.cpp
  run_summary.cpp
  interrupt_cleanup.cpp
  byte_size.cpp
  progress_meter.cpp
  compress_command.cpp
  decompress_command.cpp
  convert_command.cpp
  query_box.cpp
  compare_command.cpp
  cloud_comparison.cpp
  attribute_comparison.cpp
  verify_command.cpp
  usage_errors.cpp
  info_command.cpp
  rate_floor.cpp
  synth_command.cpp
  demo_command.cpp
  picture_options.cpp
  heatmap_file.cpp
  raster_point_writer.cpp
  render_command.cpp
)
add_library(sspc::tools ALIAS sspc_tools)
target_include_directories(sspc_tools PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_tools
  PUBLIC sspc::streaming sspc::render sspc::io sspc::engine sspc::engine_metrics sspc::engine_attributes
         sspc::synth sspc::error
         CLI11::CLI11
  PRIVATE sspc_warnings)

if(SSPC_MPI)
  target_link_libraries(sspc_tools PUBLIC sspc::streaming_mpi)
  target_compile_definitions(sspc_tools PRIVATE SSPC_WITH_MPI)
endif()

add_executable(sspc main.cpp)
target_link_libraries(sspc PRIVATE sspc::tools sspc_process sspc_warnings)
