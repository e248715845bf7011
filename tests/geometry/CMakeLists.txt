sspc_add_test(sspc_geometry_tests
  SOURCES
    kd_tree_test.cpp
    nearest_point_grid_test.cpp
    partial_kd_tree_test.cpp
    point_hash_grid_test.cpp
    radius_index_test.cpp
    nearest_points_test.cpp
    seed_selector_test.cpp
    canonical_order_test.cpp
    spacing_estimator_test.cpp
    noise_estimate_test.cpp
    surface_bending_test.cpp
    height_map_misfit_test.cpp
    local_frame_test.cpp
    radial_grid_test.cpp
    height_map_builder_test.cpp
  LIBS sspc::engine_geometry)
