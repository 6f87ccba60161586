# Sources of host/geodesic.
target_sources(patchseg_host PRIVATE
  ich_geodesic.cpp
)
