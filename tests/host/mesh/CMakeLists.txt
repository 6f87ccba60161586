patchseg_add_test(test_mesh SOURCES
  mesh_validation_test.cpp
  mesh_topology_test.cpp
  mesh_primitives_test.cpp
  loop_subdivision_test.cpp
  mannequin_test.cpp
  mesh_simplification_test.cpp
  closest_surface_point_test.cpp
  mesh_stretch_test.cpp
  mesh_perturbation_test.cpp
  class_probabilities_test.cpp
  mesh_parsers_test.cpp
  mesh_writer_test.cpp
)
