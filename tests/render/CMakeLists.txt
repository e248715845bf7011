sspc_add_test(sspc_render_tests
  SOURCES
    png_image_test.cpp
    heatmap_picture_test.cpp
    depth_raster_test.cpp
  LIBS sspc::render sspc::tools sspc::io)
