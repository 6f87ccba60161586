# host/render: PNG output, a small software mesh renderer, colour maps, curve plots, text (FreeType).
patchseg_host_module(render
  SOURCES
    rgb_image.cpp
    png_writer.cpp
    mesh_renderer.cpp
    curve_plot.cpp
    text.cpp
    color_legend.cpp
    colormap.cpp
  LINK PUBLIC PatchSeg::host_mesh PRIVATE PNG::PNG Freetype::Freetype)
