# PCL's octree compression as a command for the benchmark (peer codec).
add_executable(sspc_pcl_codec pcl_codec.cpp)
target_include_directories(sspc_pcl_codec SYSTEM PRIVATE ${SSPC_PCL_INCLUDE_DIR})
target_link_libraries(sspc_pcl_codec
  PRIVATE ${SSPC_PCL_IO_LIBRARY} ${SSPC_PCL_OCTREE_LIBRARY} ${SSPC_PCL_COMMON_LIBRARY}
          Eigen3::Eigen sspc::io sspc::error CLI11::CLI11 sspc_warnings)
