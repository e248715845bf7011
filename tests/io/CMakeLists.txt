sspc_add_test(sspc_io_tests
  SOURCES
    atomic_file_test.cpp
    output_target_test.cpp
    attribute_io_test.cpp
    attribute_section_test.cpp
    attribute_table_test.cpp
    checksum_test.cpp
    container_golden_test.cpp
    container_round_trip_test.cpp
    container_validation_test.cpp
    copc_test.cpp
    corpus_replay_test.cpp
    las_attributes_test.cpp
    las_test.cpp
    pcd_test.cpp
    ply_attributes_test.cpp
    ply_errors_test.cpp
    ply_reader_test.cpp
    ply_round_trip_test.cpp
    ply_writer_test.cpp
    point_format_test.cpp
    scene_share_test.cpp
    source_metadata_test.cpp
    xyz_test.cpp
  LIBS sspc::io)
target_compile_definitions(sspc_io_tests PRIVATE
  SSPC_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/tests/fuzz/corpus")
