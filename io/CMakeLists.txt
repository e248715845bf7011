# sspc_io: point formats, container bytes, checksums. No Eigen.
add_library(sspc_io STATIC
  atomic_file.cpp
  byte_source.cpp
  checksum.cpp
  container_format.cpp
  container_reader.cpp
  container_writer.cpp
  ply_ascii_decoder.cpp
  ply_binary_decoder.cpp
  ply_header.cpp
  ply_reader.cpp
  ply_writer.cpp
  point_reader.cpp
  sequential_reader.cpp
)
add_library(sspc::io ALIAS sspc_io)
target_include_directories(sspc_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_io
  PUBLIC sspc::error
  PRIVATE PkgConfig::XXHASH sspc_warnings)
