# Rates and speeds of the lattice point coder, run by hand.
add_library(sspc_lattice_sets STATIC lattice_sets.cpp)
target_include_directories(sspc_lattice_sets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_lattice_sets PUBLIC sspc::engine_coding sspc::io PRIVATE sspc_warnings)

add_executable(sspc_lattice_rates lattice_rates.cpp)
target_link_libraries(sspc_lattice_rates PRIVATE sspc_lattice_sets sspc::io sspc::error sspc_warnings)
target_compile_definitions(sspc_lattice_rates PRIVATE
  SSPC_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
