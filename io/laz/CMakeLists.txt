# sspc_laz: the LASzip (LAZ) point record codec, from its specification.
# Point records in, point records out: the LAS layer above gives them
# meaning. No Eigen.
add_library(sspc_laz STATIC
  laz_arithmetic_coder.cpp
  laz_chunk_scan.cpp
  laz_chunk_table.cpp
  layered_byte14.cpp
  layered_point14.cpp
  layered_point14_decoder.cpp
  layered_point14_encoder.cpp
  layered_rgb14.cpp
  layered_wavepacket14.cpp
  laz_layered_chunk.cpp
  laz_gpstime11.cpp
  laz_integer_coder.cpp
  laz_items.cpp
  laz_point10.cpp
  laz_pointwise_chunk.cpp
  laz_record_reader.cpp
  laz_record_writer.cpp
  laz_rgb12_byte.cpp
  laz_vlr.cpp
  laz_wavepacket13.cpp
)
add_library(sspc::laz ALIAS sspc_laz)
target_include_directories(sspc_laz PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_laz
  PUBLIC sspc::error
  PRIVATE TBB::tbb sspc_warnings)
