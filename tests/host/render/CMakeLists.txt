patchseg_add_test(test_host_render SOURCES
  png_writer_test.cpp
  mesh_renderer_test.cpp
  colormap_test.cpp
  curve_plot_test.cpp
  text_test.cpp
  LIBS PNG::PNG
)
