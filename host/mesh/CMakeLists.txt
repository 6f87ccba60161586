target_sources(patchseg_host PRIVATE
  mesh_topology.cpp
  mesh_geometry.cpp
  mesh_primitives.cpp
  loop_subdivision.cpp
  mesh_reader.cpp
  mesh_parsers.cpp
  mesh_validation.cpp
  mesh_stats.cpp
  mesh_writer.cpp
  mannequin.cpp
  mesh_simplification.cpp
  mesh_stretch.cpp
)
