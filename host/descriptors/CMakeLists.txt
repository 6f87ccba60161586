# Sources of host/descriptors.
target_sources(patchseg_host PRIVATE
  laplacian_spectrum.cpp
  wave_kernel_signature.cpp
  scale_invariant_hks.cpp
  vertex_curvatures.cpp
  average_geodesic_distance.cpp
  descriptor_normalization.cpp
  shape_descriptors.cpp
  npy_writer.cpp
)
