# host/patch: geodesic patches, their topology (the disk test) and the centre fan.
patchseg_host_module(patch
  SOURCES
    local_patch.cpp
    patch_topology.cpp
    center_fan.cpp
  LINK PUBLIC PatchSeg::host_geodesic)
