# Benchmarks. Everything here is optional: the PCL peer program is built only
# when PCL is found, the stage micro-benchmarks only when Google Benchmark is;
# the main build and CI need neither. bench/run.sh drives them.
option(SSPC_BUILD_BENCH "Build the benchmark programs whose packages are installed" ON)
if(NOT SSPC_BUILD_BENCH)
  return()
endif()

# PCL's own CMake package pulls in VTK, and through it MPI's C interface,
# which this C++-only project does not enable. The octree codec needs three
# libraries and their headers only: found directly.
find_path(SSPC_PCL_INCLUDE_DIR pcl/compression/octree_pointcloud_compression.h
          PATH_SUFFIXES pcl-1.15 pcl-1.14 pcl-1.13 pcl-1.12 pcl-1.11)
find_library(SSPC_PCL_IO_LIBRARY pcl_io)
find_library(SSPC_PCL_OCTREE_LIBRARY pcl_octree)
find_library(SSPC_PCL_COMMON_LIBRARY pcl_common)
if(SSPC_PCL_INCLUDE_DIR AND SSPC_PCL_IO_LIBRARY AND SSPC_PCL_OCTREE_LIBRARY AND SSPC_PCL_COMMON_LIBRARY)
  add_subdirectory(pcl)
else()
  message(STATUS "sspc bench: PCL not found, sspc_pcl_codec (the PCL peer) is not built")
endif()

add_subdirectory(lattice)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(micro)
else()
  message(STATUS "sspc bench: Google Benchmark not found, sspc_micro_bench is not built")
endif()

# The harness checks itself on sspc alone: a small generated cloud, two
# settings, every number produced and plausible. Label `bench`.
if(SSPC_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_FOUND)
    add_test(NAME bench_smoke
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh --smoke --no-build --codecs sspc
                     --python ${Python3_EXECUTABLE} --sspc $<TARGET_FILE:sspc>
                     --out ${CMAKE_CURRENT_BINARY_DIR}/smoke)
    add_test(NAME bench_harness_units
             COMMAND ${Python3_EXECUTABLE} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/py
                     -p "test_*.py")
    set_tests_properties(bench_smoke bench_harness_units PROPERTIES LABELS bench TIMEOUT 120)
  else()
    message(STATUS "sspc bench: no Python 3, the harness smoke test is not registered")
  endif()
endif()
