# Sources of host/grid_maps: the per-vertex step of paper section 3.2, from a
# vertex's geodesic patch to its grid map (disk test, harmonic or polar map,
# flow alignment, grid cells), and the flow field that orients the grids.
target_sources(patchseg_host PRIVATE
  flow_field.cpp
  flow_alignment.cpp
  grid_map_builder.cpp
  patch_grid_builder.cpp
)
