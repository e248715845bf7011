add_library(sspc_error STATIC error.cpp)
add_library(sspc::error ALIAS sspc_error)
target_include_directories(sspc_error PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(sspc_error PUBLIC cxx_std_20)
