# Sources of host/descriptors.
target_sources(patchseg_host PRIVATE
  triangle_corner_geometry.cpp
  laplace_beltrami.cpp
  laplacian_spectrum.cpp
  wave_kernel_signature.cpp
  scale_invariant_hks.cpp
  vertex_curvatures.cpp
  average_geodesic_distance.cpp
  descriptor_normalization.cpp
  shape_descriptors.cpp
  npy_writer.cpp
)
