# The Python module `sspc`: the package python/sspc (its Python half) and
# the extension sspc._core, laid out in <build>/python, which is what goes
# on sys.path (scripts/setup.sh points Debian's python3 at it).
# The module is for the Python that has Debian's numpy (python3-numpy).
set(SSPC_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
set(Python_EXECUTABLE ${SSPC_PYTHON})
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(SSPC_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "Where the built package sspc sits")
pybind11_add_module(sspc_python MODULE NO_EXTRAS
  module.cpp
  numpy_points.cpp
  python_options.cpp
)
target_link_libraries(sspc_python PRIVATE sspc_api sspc_warnings)
# The static libraries' symbols stay inside the module: calls among them
# bind directly, not through the PLT, and no other extension can clash.
target_link_options(sspc_python PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(sspc_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${SSPC_PYTHON_DIR}/sspc)
configure_file(sspc/__init__.py ${SSPC_PYTHON_DIR}/sspc/__init__.py COPYONLY)

# cmake --install: the package in the prefix's dist-packages (Debian's
# layout), e.g. /usr/local/lib/python3/dist-packages.
set(SSPC_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "Where cmake --install puts the package sspc")
install(TARGETS sspc_python LIBRARY DESTINATION ${SSPC_PYTHON_INSTALL_DIR}/sspc)
install(FILES sspc/__init__.py DESTINATION ${SSPC_PYTHON_INSTALL_DIR}/sspc)
