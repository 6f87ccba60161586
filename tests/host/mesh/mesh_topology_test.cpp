#include <catch2/catch.hpp>

#include "host/mesh/mesh_primitives.hpp"
#include "host/mesh/mesh_topology.hpp"

using namespace patchseg;

TEST_CASE("edges follow MeshCNN's order", "[mesh][topology]") {
  TriangleMesh mesh;
  mesh.vertices = Positions::Zero(4, 3);
  mesh.faces.resize(2, 3);
  mesh.faces << 0, 1, 2, 2, 1, 3;
  const MeshTopology topo = build_topology(mesh);
  REQUIRE(topo.num_edges() == 5);
  // (0,1) (1,2) (2,0) from the first face, then (1,3) (3,2): (2,1) was seen.
  const int expected[5][2] = {{0, 1}, {1, 2}, {0, 2}, {1, 3}, {2, 3}};
  for (int e = 0; e < 5; ++e) {
    CHECK(topo.edges(e, 0) == expected[e][0]);
    CHECK(topo.edges(e, 1) == expected[e][1]);
  }
  CHECK(topo.face_edges(1, 0) == 1);
  CHECK(topo.edge_faces.row_size(1) == 2);
  CHECK(topo.boundary_loops.size() == 1);
  CHECK(topo.boundary_loops[0].size() == 4);
}

TEST_CASE("closed and open primitives", "[mesh][topology]") {
  const MeshTopology sphere = build_topology(make_icosphere(1.0, 2));
  CHECK(sphere.num_components == 1);
  CHECK(sphere.boundary_loops.empty());
  const TriangleMesh tube = make_cylinder(1.0, 2.0, 12, 5);
  const MeshTopology cylinder = build_topology(tube);
  CHECK(cylinder.boundary_loops.size() == 2);
  CHECK(tube.num_vertices() - cylinder.num_edges() + tube.num_faces() == 0);
  const TriangleMesh plane = make_plane_grid(4, 3, 1.0, 1.0);
  const MeshTopology grid = build_topology(plane);
  REQUIRE(grid.boundary_loops.size() == 1);
  CHECK(grid.boundary_loops[0].size() == 14);
  CHECK(grid.vertex_neighbors.row_size(0) == 3);  // corner (0,0): right, up, diagonal
}
