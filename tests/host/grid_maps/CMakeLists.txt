patchseg_add_test(test_host_grid_maps SOURCES
  flow_field_test.cpp
  flow_alignment_test.cpp
  harmonic_fallback_test.cpp
  grid_map_builder_test.cpp
  patch_grid_builder_test.cpp
  cl_grid_cells_test.cpp
)
