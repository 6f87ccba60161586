# host/param: maps of a patch to the plane: harmonic (cotan or intrinsic Delaunay weights), polar.
patchseg_host_module(param
  SOURCES
    intrinsic_delaunay.cpp
    planar_map.cpp
    mobius_centering.cpp
    harmonic_map.cpp
    polar_map.cpp
  LINK PUBLIC PatchSeg::host_patch PatchSeg::host_geometry)
