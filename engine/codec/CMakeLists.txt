add_library(sspc_engine STATIC
  codec_parameters.cpp
  analytic_atoms.cpp
  patch_extractor.cpp
  coefficient_quantizer.cpp
  dictionary_codec.cpp
  dictionary_precision.cpp
  dictionary_size.cpp
  tile_streams.cpp
  tile_header.cpp
  normal_predictor.cpp
  seed_separation.cpp
  tile_encoder.cpp
  patch_reconstruction.cpp
  direct_lattice.cpp
  sensor_sweep.cpp
  sensor_locator.cpp
  cell_sequence.cpp
  direct_stream.cpp
  density_balance.cpp
  direct_fill.cpp
  kept_points.cpp
  tile_decoder.cpp
  surface_sampler.cpp
  lattice_thinning.cpp
)
add_library(sspc::engine ALIAS sspc_engine)
target_include_directories(sspc_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_engine
  PUBLIC sspc::engine_geometry sspc::engine_coding sspc::engine_dictionary
  PRIVATE sspc_warnings)
