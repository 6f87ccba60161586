patchseg_add_test(test_host_geometry SOURCES
  cotangent_laplacian_test.cpp
  surface_geometry_test.cpp
  dirichlet_solve_test.cpp
)
