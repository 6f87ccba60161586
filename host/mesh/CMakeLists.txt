# host/mesh: the triangle mesh and per-element data; reading, validation, writing, topology,
# simplification, subdivision.
patchseg_host_module(mesh
  SOURCES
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
    closest_surface_point.cpp
    mesh_stretch.cpp
    mesh_perturbation.cpp
  LINK PUBLIC PatchSeg::host_core Eigen3::Eigen PRIVATE OpenMeshCore OpenMeshTools)
