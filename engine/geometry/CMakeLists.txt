add_library(sspc_engine_geometry STATIC
  kd_tree.cpp
  nearest_point_grid.cpp
  partial_kd_tree.cpp
  point_hash_grid.cpp
  radius_index.cpp
  nearest_points.cpp
  spacing_estimator.cpp
  surface_bending.cpp
  height_map_misfit.cpp
  seed_selector.cpp
  canonical_order.cpp
  local_frame.cpp
  radial_grid.cpp
  height_bounds.cpp
  height_map_builder.cpp
)
add_library(sspc::engine_geometry ALIAS sspc_engine_geometry)
target_include_directories(sspc_engine_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_engine_geometry
  PUBLIC sspc::error Eigen3::Eigen nanoflann::nanoflann
  PRIVATE sspc_warnings)
