# sspc_streaming: composes io/ and engine/ into file-level jobs, with TBB.
add_library(sspc_streaming STATIC
  cloud_loader.cpp
  compressor.cpp
  converter.cpp
  container_check.cpp
  dictionary_pass.cpp
  resource_plan.cpp
  tile_attributes.cpp
  kept_tiles.cpp
  tile_encoding.cpp
  tile_reading.cpp
  decompressor.cpp
  salvage.cpp
  bucket_file.cpp
  scratch_dir.cpp
  tile_bucketer.cpp
  cell_grid.cpp
  tile_layout.cpp
)
add_library(sspc::streaming ALIAS sspc_streaming)
target_include_directories(sspc_streaming PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_streaming
  PUBLIC sspc::io sspc::engine sspc::engine_attributes TBB::tbb
  PRIVATE sspc_warnings)
