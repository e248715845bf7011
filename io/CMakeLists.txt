# sspc_io: point formats, container bytes, checksums, PNG pictures. No Eigen.
add_library(sspc_io STATIC
  atomic_file.cpp
  output_target.cpp
  attribute_blob.cpp
  attribute_selection.cpp
  temporary_paths.cpp
  byte_cursor.cpp
  byte_source.cpp
  checksum.cpp
  container_format.cpp
  container_reader.cpp
  frame_scanner.cpp
  container_writer.cpp
  copc_index.cpp
  counted_point_reader.cpp
  las_format.cpp
  las_point_fields.cpp
  las_reader.cpp
  las_writer.cpp
  multi_file_reader.cpp
  scene_share.cpp
  pcd_header.cpp
  pcd_reader.cpp
  pcd_writer.cpp
  ply_ascii_decoder.cpp
  ply_binary_decoder.cpp
  ply_header.cpp
  ply_reader.cpp
  ply_writer.cpp
  point_attributes.cpp
  point_encoding.cpp
  point_format.cpp
  point_reader.cpp
  point_writer.cpp
  png_image.cpp
  region_filter.cpp
  source_metadata.cpp
  sequential_reader.cpp
  text_lines.cpp
  xyz_reader.cpp
  xyz_writer.cpp
)
add_library(sspc::io ALIAS sspc_io)
target_include_directories(sspc_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_io
  PUBLIC sspc::error sspc::laz
  PRIVATE PkgConfig::XXHASH PNG::PNG TBB::tbb sspc_warnings)
