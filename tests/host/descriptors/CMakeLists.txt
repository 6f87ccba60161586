patchseg_add_test(test_host_descriptors SOURCES
  laplacian_spectrum_test.cpp
  wave_kernel_signature_test.cpp
  scale_invariant_hks_test.cpp
  vertex_curvatures_test.cpp
  position_smoothing_test.cpp
  average_geodesic_distance_test.cpp
  descriptor_normalization_test.cpp
  shape_descriptors_test.cpp
  npy_writer_test.cpp
  npy_reader_test.cpp
)
