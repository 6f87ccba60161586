# Sources of host/render: PNG output and a small software mesh renderer.
target_sources(patchseg_host PRIVATE
  rgb_image.cpp
  png_writer.cpp
  mesh_renderer.cpp
  curve_plot.cpp
  colormap.cpp
)
