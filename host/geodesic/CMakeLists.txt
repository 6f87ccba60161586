# Sources of host/geodesic.
target_sources(patchseg_host PRIVATE
  ich_geodesic.cpp
)
# Compiled alone in unity builds: its solver's members use types of the
# file's anonymous namespace, which g++ flags (-Wsubobject-linkage) in any
# file included by another.
set_source_files_properties(ich_geodesic.cpp TARGET_DIRECTORY patchseg_host PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
