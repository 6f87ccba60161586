# host/grid_maps: the per-vertex step of paper section 3.2, from a vertex's geodesic patch to its
# grid map (disk test, harmonic or polar map, flow alignment, grid cells), and the flow field that
# orients the grids.
patchseg_host_module(grid_maps
  SOURCES
    flow_field.cpp
    flow_alignment.cpp
    grid_map_builder.cpp
    cl_grid_cells.cpp
    patch_grid_builder.cpp
  LINK PUBLIC PatchSeg::host_param PatchSeg::host_raster)
