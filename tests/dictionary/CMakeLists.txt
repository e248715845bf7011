sspc_add_test(sspc_dictionary_tests
  SOURCES
    dictionary_speed.cpp
    test_atom_seeding.cpp
    test_atom_update.cpp
    test_batch_omp.cpp
    test_ksvd.cpp
    test_sparse_code.cpp
  LIBS sspc::engine_dictionary)
