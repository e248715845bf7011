# sspc_render: pictures of clouds in memory, no files. Projection
# (orthographic top, front, side views), z-buffer and depth shading, the
# colour map, the bitmap font, the heat map and its legend. It draws into
# io::RgbImage; io/png_image writes that to a file, tools/ feeds the points.
add_library(sspc_render STATIC
  colour_map.cpp
  bitmap_font.cpp
  view.cpp
  depth_raster.cpp
  heatmap_picture.cpp
  preview_picture.cpp
)
add_library(sspc::render ALIAS sspc_render)
target_include_directories(sspc_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sspc_render PUBLIC sspc::io sspc::error PRIVATE sspc_warnings)
