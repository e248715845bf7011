# libFuzzer targets (SSPC_BUILD_FUZZERS=ON, clang). Each target feeds
# arbitrary bytes to one decoder entry point; its only oracle is "no crash,
# no sanitizer report, no exception other than sspc::Error".
# Use a build directory of its own: sspc_io is built there without checksum
# comparisons (see below), so the unit tests do not belong in it.
#   cmake -S . -B build-fuzz -DSSPC_BUILD_FUZZERS=ON -DSSPC_BUILD_TESTS=OFF \
#         -DCMAKE_CXX_COMPILER=clang++
#   ./build-fuzz/tests/fuzz/fuzz_ply_reader tests/fuzz/corpus/fuzz_ply_reader
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SSPC_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()

set(SSPC_FUZZ_SANITIZERS address,undefined)
# The library under test gets coverage instrumentation and sanitizers too,
# and skips its checksum comparisons (FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION,
# the libFuzzer convention) so that mutations reach the checks behind them.
target_compile_options(sspc_io PRIVATE
  -fsanitize=fuzzer-no-link,${SSPC_FUZZ_SANITIZERS} -fno-omit-frame-pointer
  -fno-sanitize-recover=undefined)
target_compile_definitions(sspc_io PRIVATE FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)

# sspc_add_fuzzer(name [libraries...]): the target name.cpp, linked with
# the libraries it drives (sspc::io when none are named).
function(sspc_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE
    -fsanitize=fuzzer,${SSPC_FUZZ_SANITIZERS} -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${SSPC_FUZZ_SANITIZERS})
  set(libraries ${ARGN})
  if(NOT libraries)
    set(libraries sspc::io)
  endif()
  target_link_libraries(${name} PRIVATE ${libraries} sspc_warnings)
endfunction()

sspc_add_fuzzer(fuzz_ply_reader)
sspc_add_fuzzer(fuzz_las_reader)
sspc_add_fuzzer(fuzz_pcd_reader)
sspc_add_fuzzer(fuzz_xyz_reader)
sspc_add_fuzzer(fuzz_source_metadata)
sspc_add_fuzzer(fuzz_container_reader)

# Pointwise LAZ chunks and chunk tables (sspc_laz is instrumented below).
sspc_add_fuzzer(fuzz_laz_reader)
target_link_libraries(fuzz_laz_reader PRIVATE sspc::laz)

# sspc_laz gets the instrumentation of sspc_io; then one layered LAZ chunk.
target_compile_options(sspc_laz PRIVATE
  -fsanitize=fuzzer-no-link,${SSPC_FUZZ_SANITIZERS} -fno-omit-frame-pointer
  -fno-sanitize-recover=undefined)
sspc_add_fuzzer(fuzz_laz_layered)
target_link_libraries(fuzz_laz_layered PRIVATE sspc::laz)

# Tile payloads against a fixed valid container built in memory: the engine
# libraries it drives get the same instrumentation.
foreach(lib sspc_engine sspc_engine_coding sspc_engine_geometry sspc_engine_dictionary sspc_engine_attributes)
  target_compile_options(${lib} PRIVATE
    -fsanitize=fuzzer-no-link,${SSPC_FUZZ_SANITIZERS} -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
endforeach()
sspc_add_fuzzer(fuzz_tile_decoder sspc::engine)
# One attribute stream against a fixed small cloud, as both kinds.
sspc_add_fuzzer(fuzz_attribute_decoder sspc::engine_attributes)
# A dictionary blob in either layout.
sspc_add_fuzzer(fuzz_dictionary_decoder sspc::engine)
# One tile of kept points, after its tile header.
sspc_add_fuzzer(fuzz_kept_points sspc::engine)
# A damaged container salvaged by scanning its frames: the two streaming
# sources the scan needs, not the streaming library with its jobs.
sspc_add_fuzzer(fuzz_salvage sspc::engine)
target_sources(fuzz_salvage PRIVATE ${PROJECT_SOURCE_DIR}/streaming/salvage.cpp
                                    ${PROJECT_SOURCE_DIR}/streaming/tile_reading.cpp)
target_include_directories(fuzz_salvage PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_salvage PRIVATE sspc::io TBB::tbb)

# Every fuzz target and nothing else: `cmake --build build-fuzz --target
# sspc_fuzzers` skips the tools, tests and benchmarks this tree does not need.
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz_targets.cmake)
add_custom_target(sspc_fuzzers)
foreach(entry ${SSPC_FUZZ_TARGETS})
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 target)
  add_dependencies(sspc_fuzzers ${target})
endforeach()
