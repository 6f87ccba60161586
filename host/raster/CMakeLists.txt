# Sources of host/raster.
target_sources(patchseg_host PRIVATE
  reference_raster.cpp
  cl_raster.cpp
)
