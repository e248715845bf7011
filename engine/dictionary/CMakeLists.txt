# sspc_engine_dictionary: batch OMP sparse coding and approximate K-SVD.
add_library(sspc_engine_dictionary STATIC
  atom_seeding.cpp
  atom_update.cpp
  batch_omp.cpp
  correlation.cpp
  ksvd.cpp
  sparse_code.cpp
)
add_library(sspc::engine_dictionary ALIAS sspc_engine_dictionary)
target_include_directories(sspc_engine_dictionary PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_engine_dictionary
  PUBLIC sspc::error Eigen3::Eigen
  PRIVATE sspc_warnings)
# Results must be bit-identical across machines: never fuse a*b+c into an FMA,
# even when a build enables an instruction set that has one.
target_compile_options(sspc_engine_dictionary PRIVATE -ffp-contract=off)
