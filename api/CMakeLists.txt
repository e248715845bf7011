# The sspc library: the public API of include/sspc over streaming/, as
# objects the shared libsspc and the Python module are both made of.
# The install directories first: the target's install interface names them.
include(GNUInstallDirs)
add_library(sspc_api OBJECT
  compress.cpp
  container.cpp
  conversions.cpp
  decompress.cpp
  memory_point_writer.cpp
  point_spool.cpp
)
target_include_directories(sspc_api PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR})
target_compile_definitions(sspc_api PRIVATE SSPC_VERSION="${PROJECT_VERSION}")
target_link_libraries(sspc_api PUBLIC sspc::streaming sspc::error sspc_process PRIVATE sspc_warnings)

# The allocator settings of sspc/process.hpp, alone: the command line uses
# them too, without the rest of the library.
add_library(sspc_process STATIC process_tuning.cpp)
target_include_directories(sspc_process PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(sspc_process PRIVATE sspc_warnings)

# libsspc.so: the engine, io and streaming linked in; its headers name only
# the standard library, so users need neither Eigen nor TBB headers.
add_library(sspc_library SHARED)
add_library(sspc::sspc ALIAS sspc_library)
target_link_libraries(sspc_library PRIVATE sspc_api)
# The error type's functions whole (error_code_name), and the allocator
# settings, since users call them where the library itself does not.
target_link_options(sspc_library PRIVATE -Wl,--no-undefined
  -Wl,--whole-archive $<TARGET_FILE:sspc_error> $<TARGET_FILE:sspc_process> -Wl,--no-whole-archive)
# error/error.hpp is the one error type of every layer; it is installed as
# sspc/core/error/error.hpp, where sspc/error.hpp finds it.
target_include_directories(sspc_library INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sspc/core>)
target_compile_features(sspc_library INTERFACE cxx_std_20)
set_target_properties(sspc_library PROPERTIES
  OUTPUT_NAME sspc
  EXPORT_NAME sspc
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})

# cmake --install: the library, its headers, the command line and a package
# config, so that find_package(sspc) gives sspc::sspc.
include(CMakePackageConfigHelpers)
install(TARGETS sspc_library EXPORT sspcTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS sspc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/sspc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_SOURCE_DIR}/error/error.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sspc/core/error)
set(SSPC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sspc)
install(EXPORT sspcTargets NAMESPACE sspc:: DESTINATION ${SSPC_CMAKE_DIR})
configure_package_config_file(sspcConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/sspcConfig.cmake
  INSTALL_DESTINATION ${SSPC_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sspcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sspcConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sspcConfigVersion.cmake
  DESTINATION ${SSPC_CMAKE_DIR})
