# Sources of host/patch.
target_sources(patchseg_host PRIVATE
  local_patch.cpp
  patch_topology.cpp
  center_fan.cpp
)
