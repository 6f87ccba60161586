patchseg_add_test(test_host_patch SOURCES
  local_patch_test.cpp
  patch_topology_test.cpp
  center_fan_test.cpp
)
