patchseg_add_test(test_host_param SOURCES
  harmonic_map_test.cpp
  harmonic_fallback_test.cpp
  polar_map_test.cpp
  flow_field_test.cpp
  flow_alignment_test.cpp
)
