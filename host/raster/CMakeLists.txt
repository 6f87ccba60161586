# host/raster: the grid layout, and grid maps plus descriptors to the network's input tensor (OpenCL
# and a C++ reference).
patchseg_host_module(raster
  SOURCES
    reference_raster.cpp
    cl_raster.cpp
  LINK PUBLIC PatchSeg::host_cl Eigen3::Eigen)
