# The fuzz targets, each as "target:corpus directory under tests/fuzz/corpus".
# Read by tests/fuzz/CMakeLists.txt (which builds them) and by
# tests/fuzz/fuzz_tests.cmake (which runs them from the main tree).
set(SSPC_FUZZ_TARGETS
  fuzz_ply_reader:fuzz_ply_reader
  fuzz_las_reader:fuzz_las_reader
  fuzz_pcd_reader:fuzz_pcd_reader
  fuzz_xyz_reader:fuzz_xyz_reader
  fuzz_source_metadata:fuzz_source_metadata
  fuzz_container_reader:fuzz_container_reader
  fuzz_laz_reader:fuzz_laz_reader
  fuzz_tile_decoder:tile_decoder
  fuzz_attribute_decoder:attribute_decoder
  fuzz_laz_layered:fuzz_laz_layered
  fuzz_kept_points:fuzz_kept_points
  fuzz_salvage:fuzz_salvage
  fuzz_dictionary_decoder:fuzz_dictionary_decoder
)
