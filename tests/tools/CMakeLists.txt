sspc_add_test(sspc_synth_tests
  SOURCES
    portable_math_test.cpp
    range_scan_test.cpp
    relief_scene_test.cpp
    relief_scan_test.cpp
    point_count_test.cpp
    synth_command_test.cpp
  LIBS sspc::synth sspc::tools)

sspc_add_test(sspc_city_tests
  SOURCES
    city_scan_test.cpp
    city_synth_command_test.cpp
  LIBS sspc::synth sspc::tools)

sspc_add_test(sspc_lidar_tests
  SOURCES spinning_scan_test.cpp spinning_scan_options_test.cpp
  LIBS sspc::synth)

sspc_add_test(sspc_tool_tests
  SOURCES progress_meter_test.cpp rate_floor_test.cpp
  LIBS sspc::tools)

# The executable's exit statuses and refusals, end to end.
add_test(NAME sspc_cli_exit_codes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_exit_codes.sh $<TARGET_FILE:sspc>)
set_tests_properties(sspc_cli_exit_codes PROPERTIES TIMEOUT 300)

# Damaged LAZ (cut, a chunk changed, a wrong chunk table, an unknown
# compressor or item version, a point count the chunks disagree with):
# exit 1 naming the file and the chunk, no output; a lost table rebuilt;
# a COPC (variable chunks) without its table refused (skipped without shared/).
add_test(NAME sspc_laz_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/laz_bad_input.sh $<TARGET_FILE:sspc>)
set_tests_properties(sspc_laz_bad_input PROPERTIES TIMEOUT 300)

# Damaged containers: verify names the damaged part, --skip-corrupt keeps
# exactly the intact tiles (20 random flips, every footer byte, 20 cuts;
# docs/robustness.md has the large run).
add_test(NAME sspc_corruption_sweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/corruption_sweep.sh $<TARGET_FILE:sspc> 16 16 1)
# Refused writes and signals leave no partial output or scratch files.
add_test(NAME sspc_no_partial_output
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_partial_output.sh $<TARGET_FILE:sspc>)
set_tests_properties(sspc_corruption_sweep sspc_no_partial_output PROPERTIES LABELS tools TIMEOUT 300)
# compress --resume killed part way (SIGKILL, SIGTERM) and run again: the
# bytes of a run never stopped, only the unfinished tiles coded again.
add_test(NAME sspc_resume_after_kill
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_after_kill.sh $<TARGET_FILE:sspc>)
set_tests_properties(sspc_resume_after_kill PROPERTIES LABELS tools TIMEOUT 300)
# One job over 2 and 3 MPI ranks: the bytes of one process (text, PCD and
# COPC cut among the ranks too), a failing rank, a killed rank and a resume
# on another rank count.
if(SSPC_MPI)
  add_test(NAME sspc_mpi_compress
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_compress.sh ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:sspc>
                   ${SSPC_SHARED_DATA})
  set_tests_properties(sspc_mpi_compress PROPERTIES LABELS tools TIMEOUT 300)
endif()
# Outputs that are not regular files (stdout, /dev/null, FIFOs, links) are
# written through or followed, never replaced; pipes end to end give the
# same points as files; default output names.
add_test(NAME sspc_outputs_and_pipes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/outputs_and_pipes.sh $<TARGET_FILE:sspc>)
set_tests_properties(sspc_outputs_and_pipes PROPERTIES LABELS tools TIMEOUT 300)

sspc_add_test(sspc_bad_data_tests
  SOURCES bad_data_test.cpp
  LIBS sspc::synth sspc::streaming sspc::engine_metrics)

# The decoded point count against the input's, end to end at the bench's
# settings.
sspc_add_test(sspc_point_count_tests
  SOURCES decoded_point_count_test.cpp
  LIBS sspc::synth sspc::streaming)

# Attribute metrics of `sspc compare`: in-process on built clouds, and end
# to end with the JSON parsed by python3.
sspc_add_test(sspc_attribute_comparison_tests
  SOURCES attribute_comparison_test.cpp
  LIBS sspc::tools)
add_test(NAME sspc_compare_attributes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_attributes.sh $<TARGET_FILE:sspc> ${SSPC_SHARED_DATA})
set_tests_properties(sspc_compare_attributes PROPERTIES LABELS tools TIMEOUT 300 SKIP_RETURN_CODE 77)

# compare --heatmap and render end to end: PNGs of the asked size, refused
# arguments exit 2 with no picture left.
add_test(NAME sspc_pictures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pictures.sh $<TARGET_FILE:sspc>)
set_tests_properties(sspc_pictures PROPERTIES LABELS tools TIMEOUT 300)
