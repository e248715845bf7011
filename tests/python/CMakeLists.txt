# The Python module, with pytest (Debian's python3-pytest), against the
# command line built beside it.
add_test(NAME sspc_python_tests
         COMMAND ${SSPC_PYTHON} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(sspc_python_tests PROPERTIES LABELS python TIMEOUT 300
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${SSPC_PYTHON_DIR};SSPC_CLI=$<TARGET_FILE:sspc>;SSPC_SHARED_DATA=${SSPC_SHARED_DATA}")
