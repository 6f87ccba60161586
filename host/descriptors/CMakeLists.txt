# host/descriptors: shape descriptors: spectrum, WKS, SI-HKS, curvatures, AGD, normalization.
patchseg_host_module(descriptors
  SOURCES
    laplacian_spectrum.cpp
    wave_kernel_signature.cpp
    scale_invariant_hks.cpp
    position_smoothing.cpp
    vertex_curvatures.cpp
    average_geodesic_distance.cpp
    descriptor_normalization.cpp
    shape_descriptors.cpp
    npy_writer.cpp
    npy_reader.cpp
  LINK PUBLIC PatchSeg::host_geodesic PatchSeg::host_geometry PRIVATE Spectra::Spectra)
