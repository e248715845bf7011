# sspc_streaming: composes io/ and engine/ into file-level jobs, with TBB.
add_library(sspc_streaming STATIC
  cloud_loader.cpp
  compressor.cpp
  compression_job.cpp
  tile_coding.cpp
  job_journal.cpp
  converter.cpp
  container_check.cpp
  dictionary_pass.cpp
  resource_plan.cpp
  tile_attributes.cpp
  priority_jobs.cpp
  kept_tiles.cpp
  tile_encoding.cpp
  tile_reading.cpp
  nearest_attributes.cpp
  decompressor.cpp
  salvage.cpp
  bucket_file.cpp
  scratch_dir.cpp
  tile_bucketer.cpp
  coordinate_sample.cpp
  point_block_bytes.cpp
  bucketing_exchange.cpp
  cell_grid.cpp
  rank_progress.cpp
  rank_parts.cpp
  tile_layout.cpp
  large_block_cache.cpp
)
add_library(sspc::streaming ALIAS sspc_streaming)
target_include_directories(sspc_streaming PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_streaming
  PUBLIC sspc::io sspc::engine sspc::engine_attributes TBB::tbb
  PRIVATE sspc_warnings)

# The MPI job, in a library of its own so that only it (and the command
# line that calls it) sees MPI.
if(SSPC_MPI)
  add_library(sspc_streaming_mpi STATIC mpi_compression.cpp mpi_container_file.cpp mpi_bucketing_group.cpp)
  add_library(sspc::streaming_mpi ALIAS sspc_streaming_mpi)
  target_link_libraries(sspc_streaming_mpi
    PUBLIC sspc::streaming MPI::MPI_CXX
    PRIVATE sspc_warnings)
endif()
