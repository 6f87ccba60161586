# host/geodesic: exact ICH geodesics.
patchseg_host_module(geodesic
  SOURCES
    ich_geodesic.cpp
  LINK PUBLIC PatchSeg::host_mesh)
# Compiled alone in unity builds: its solver's members use types of the
# file's anonymous namespace, which g++ flags (-Wsubobject-linkage) in any
# file included by another.
set_source_files_properties(ich_geodesic.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
