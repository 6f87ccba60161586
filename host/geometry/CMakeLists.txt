# host/geometry: the per-mesh differential geometry shared by the descriptors, the flow field and
# the grid maps (corner angles and areas, the cotangent Laplacian and mass matrix, and the object
# that builds them once).
patchseg_host_module(geometry
  SOURCES
    triangle_corner_geometry.cpp
    cotangent_laplacian.cpp
    laplace_beltrami.cpp
    surface_geometry.cpp
    dirichlet_solve.cpp
  LINK PUBLIC PatchSeg::host_mesh)
