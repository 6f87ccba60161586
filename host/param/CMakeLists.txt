# Sources of host/param.
target_sources(patchseg_host PRIVATE
  intrinsic_delaunay.cpp
  planar_map.cpp
  mobius_centering.cpp
  harmonic_map.cpp
  polar_map.cpp
)
