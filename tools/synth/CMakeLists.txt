# sspc_synth: deterministic scan-like clouds for the demo, tests and bench.
add_library(sspc_synth STATIC
  point_count.cpp
  scan_holes.cpp
  range_scan.cpp
  relief_ornaments.cpp
  relief_strokes.cpp
  relief_scene.cpp
  relief_scan.cpp
  city_lot.cpp
  city_sheets.cpp
  city_scene.cpp
  city_scan.cpp
  street_scene.cpp
  spinning_scan.cpp
  world_pose.cpp
)
add_library(sspc::synth ALIAS sspc_synth)
target_include_directories(sspc_synth PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_synth
  PUBLIC sspc::io sspc::error
  PRIVATE sspc_warnings)
# The clouds must be bit-identical across machines: no fused multiply-adds,
# which some targets would otherwise contract a * b + c into.
target_compile_options(sspc_synth PRIVATE -ffp-contract=off)
