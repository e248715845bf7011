find_package(Catch2 2 REQUIRED)
include(Catch)

# One Catch2 main shared by every test executable.
add_library(sspc_test_main OBJECT test_main.cpp)
target_link_libraries(sspc_test_main PUBLIC Catch2::Catch2)

# Where the real scans live; tests that need them skip when it is absent.
set(SSPC_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Directory with the real scans used by optional tests")

# sspc_add_test(NAME sources... LIBS libs...)
function(sspc_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE sspc_test_main ${T_LIBS} sspc_warnings)
  target_compile_definitions(${name} PRIVATE
    SSPC_SHARED_DATA="${SSPC_SHARED_DATA}"
    SSPC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT 600)
endfunction()

foreach(area io laz geometry coding dictionary metrics attributes codec tools streaming render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# The libFuzzer targets of a clang tree of their own (see tests/fuzz/fuzz_tests.cmake).
set(SSPC_FUZZ_BUILD_DIR "" CACHE PATH "Build tree of the fuzz targets (-DSSPC_BUILD_FUZZERS=ON, clang); empty: no fuzz tests")
if(SSPC_FUZZ_BUILD_DIR)
  include(fuzz/fuzz_tests.cmake)
endif()
