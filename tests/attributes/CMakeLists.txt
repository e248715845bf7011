sspc_add_test(sspc_attribute_tests
  SOURCES
    attribute_transfer_test.cpp
    coding_order_test.cpp
    attribute_coder_test.cpp
    attribute_real_data_test.cpp
    sequence_coding_test.cpp
  LIBS sspc::engine_attributes)
