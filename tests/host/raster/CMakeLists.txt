patchseg_add_test(test_host_raster_cl SOURCES
  cl_raster_test.cpp
)
patchseg_add_test(test_host_raster SOURCES
  reference_raster_test.cpp
)
