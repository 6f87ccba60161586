patchseg_add_test(test_host_param SOURCES
  harmonic_map_test.cpp
  polar_map_test.cpp
)
