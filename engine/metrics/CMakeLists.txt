# sspc_engine_metrics: MPEG-style distortion between two clouds (D1, D2,
# PSNR, Hausdorff) and the PCA normals D2 projects on.
add_library(sspc_engine_metrics STATIC
  normal_estimator.cpp
  spatial_order.cpp
  cloud_metrics.cpp
)
add_library(sspc::engine_metrics ALIAS sspc_engine_metrics)
target_include_directories(sspc_engine_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_engine_metrics
  PUBLIC sspc::engine_geometry
  PRIVATE sspc_warnings)
