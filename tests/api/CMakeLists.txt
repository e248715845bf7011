# The public API (include/sspc) in process, and the installed package used
# from outside the tree.
sspc_add_test(sspc_library_tests
  SOURCES library_test.cpp
  LIBS sspc_api sspc::synth sspc::io)

# cmake --install into a scratch prefix, then examples/ configured against
# it with find_package(sspc), built and run.
add_test(NAME sspc_installed_example
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/installed_example.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR}/examples ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER}
                 $<$<BOOL:${SSPC_BUILD_PYTHON}>:${SSPC_PYTHON}>)
set_tests_properties(sspc_installed_example PROPERTIES LABELS api TIMEOUT 300)
