# Sources of host/raster.
target_sources(patchseg_host PRIVATE
  grid_map_builder.cpp
  reference_raster.cpp
  patch_grid_builder.cpp
  cl_raster.cpp
)
