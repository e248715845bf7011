cmake_minimum_required(VERSION 3.25)
project(sspc VERSION 0.1.0 LANGUAGES CXX)

option(SSPC_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SSPC_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(SSPC_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SSPC_BUILD_PYTHON "Build the Python module (pybind11, numpy)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The static libraries go into the shared libsspc and the Python module, so
# all code is position independent; without semantic interposition GCC
# still inlines and calls directly within a library, as it would for an
# executable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-fno-semantic-interposition)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(zstd REQUIRED)
find_package(nanoflann REQUIRED)
find_package(CLI11 REQUIRED)
# libpng (Debian libpng-dev): the pictures of `compare --heatmap` and `render`.
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

# One compression job over the ranks of an MPI job (streaming/mpi_compression.hpp):
# built when MPI is found; the rest of sspc never needs it.
find_package(MPI COMPONENTS CXX QUIET)
option(SSPC_MPI "Build the MPI job: mpirun -np N sspc compress (needs MPI, e.g. libopenmpi-dev)" ${MPI_CXX_FOUND})
if(SSPC_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "SSPC_MPI is on but no MPI was found (Debian: libopenmpi-dev)")
endif()

add_library(sspc_warnings INTERFACE)
target_compile_options(sspc_warnings INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12's libstdc++ trips its own -Wrestrict and -Wstringop-overread on
# string concatenation and on comparing byte vectors once inlined (GCC bug
# 105329 and its kin): false positives inside the library's headers.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(sspc_warnings INTERFACE -Wno-restrict -Wno-stringop-overread)
endif()
# Warnings as errors where the build is checked (scripts/setup.sh, which the
# test command and CI run): none may come back.
option(SSPC_WERROR "Treat compiler warnings as errors" OFF)
if(SSPC_WERROR)
  target_compile_options(sspc_warnings INTERFACE -Werror)
endif()
if(SSPC_SANITIZE)
  target_compile_options(sspc_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(sspc_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(error)
add_subdirectory(io/laz)
add_subdirectory(io)
add_subdirectory(engine)
add_subdirectory(streaming)
add_subdirectory(render)
add_subdirectory(tools)
add_subdirectory(api)
if(SSPC_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(SSPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/api)
  if(SSPC_BUILD_PYTHON)
    add_subdirectory(tests/python)
  endif()
endif()
if(SSPC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(bench)
