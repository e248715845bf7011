# sspc_engine_coding: byte streams, the adaptive binary range coder, integer
# and symbol models on it, and zstd frames.
add_library(sspc_engine_coding STATIC
  byte_stream.cpp
  gap_model.cpp
  occupancy_contexts.cpp
  occupancy_tree_coder.cpp
  lattice_point_coder.cpp
  range_coder.cpp
  residual_model.cpp
  integer_models.cpp
  logistic_mixer.cpp
  zstd_stream.cpp
)
add_library(sspc::engine_coding ALIAS sspc_engine_coding)
target_include_directories(sspc_engine_coding PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_engine_coding
  PUBLIC sspc::error
  PRIVATE zstd::libzstd_shared sspc_warnings)
