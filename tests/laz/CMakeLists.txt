sspc_add_test(sspc_laz_tests
  SOURCES
    laz_chunk_scan_test.cpp
    laz_coder_test.cpp
    laz_corpus_replay_test.cpp
    laz_errors_test.cpp
    layered_chunk_test.cpp
    layered_copc_test.cpp
    laz_real_files_test.cpp
  LIBS sspc::laz sspc::io TBB::tbb)
target_compile_definitions(sspc_laz_tests PRIVATE
  SSPC_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/tests/fuzz/corpus")
