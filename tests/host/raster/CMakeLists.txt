patchseg_add_test(test_host_raster_cl SOURCES
  cl_raster_test.cpp
)
patchseg_add_test(test_host_raster SOURCES
  grid_map_builder_test.cpp
  reference_raster_test.cpp
  patch_grid_builder_test.cpp
)
