# sspc_engine_attributes: per-point attributes on a tile's decoded points:
# their transfer from the input points and their coding in a spatial order
# both sides derive from the decoded positions.
add_library(sspc_engine_attributes STATIC
  attribute_transfer.cpp
  coding_order.cpp
  recurring_residuals.cpp
  attribute_coder.cpp
  continuous_coder.cpp
  categorical_coder.cpp
)
add_library(sspc::engine_attributes ALIAS sspc_engine_attributes)
target_include_directories(sspc_engine_attributes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_engine_attributes
  PUBLIC sspc::engine_geometry sspc::engine_coding
  PRIVATE sspc_warnings)
# The decoder must rebuild the encoder's predictions bit for bit: never fuse
# a*b+c into an FMA, even when a build enables an instruction set that has one.
target_compile_options(sspc_engine_attributes PRIVATE -ffp-contract=off)
