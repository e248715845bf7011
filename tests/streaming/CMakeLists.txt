sspc_add_test(sspc_streaming_tests
  SOURCES
    tile_layout_test.cpp
    bucket_file_test.cpp
    scratch_dir_test.cpp
    tile_bucketer_test.cpp
    tiled_pipeline_test.cpp
    golden_container_test.cpp
    container_check_test.cpp
    geo_round_trip_test.cpp
    error_bound_test.cpp
    adaptive_radius_test.cpp
    attribute_pipeline_test.cpp
    kept_points_pipeline_test.cpp
    decode_spacing_test.cpp
    point_order_test.cpp
    rank_progress_test.cpp
    rank_parts_test.cpp
    low_rate_test.cpp
    large_block_cache_test.cpp
    priority_jobs_test.cpp
  LIBS sspc::streaming sspc::engine_metrics)
target_compile_definitions(sspc_streaming_tests PRIVATE
  SSPC_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/data/golden")

# A LiDAR frame in world coordinates, its sensor found and swept around.
sspc_add_test(sspc_posed_sensor_tests
  SOURCES posed_sensor_test.cpp
  LIBS sspc::streaming sspc::synth sspc::engine_metrics)

# Resumable compression: stopped runs resumed from their journal give the
# same bytes; journals of other jobs, cut or damaged, cost only their tiles.
sspc_add_test(sspc_resume_tests
  SOURCES resume_test.cpp
  LIBS sspc::streaming)

# Containers whose tile index is unusable: frames found by scanning, cut
# at every frame boundary and inside every frame.
sspc_add_test(sspc_salvage_tests
  SOURCES salvage_test.cpp frame_scanner_test.cpp
  LIBS sspc::streaming)
target_compile_definitions(sspc_salvage_tests PRIVATE
  SSPC_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/tests/fuzz/corpus")

# Several files as one scene: a split relief, frames that disagree.
sspc_add_test(sspc_multi_file_tests
  SOURCES multi_file_test.cpp
  LIBS sspc::streaming sspc::engine_metrics)

# A crop on input against a copy cropped beforehand, on LAS and COPC.
sspc_add_test(sspc_crop_tests
  SOURCES crop_test.cpp
  LIBS sspc::streaming)

# Not a test: buckets a synthetic cloud of a given size, for measuring the
# peak memory of pass 1 with /usr/bin/time -v.
add_executable(sspc_bucket_driver bucket_driver.cpp)
target_link_libraries(sspc_bucket_driver PRIVATE sspc::streaming sspc_warnings)
