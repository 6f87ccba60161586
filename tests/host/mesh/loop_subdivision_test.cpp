#include <catch2/catch.hpp>

#include "host/mesh/loop_subdivision.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_primitives.hpp"

using namespace patchseg;

TEST_CASE("Loop subdivision quadruples faces and keeps planes flat", "[mesh][subdivision]") {
  const TriangleMesh plane = make_plane_grid(3, 3, 1.0, 1.0, 0.2, 3);
  const LoopSubdivision once = loop_subdivide(plane);
  CHECK(once.mesh.num_faces() == 4 * plane.num_faces());
  CHECK(once.parent_face[4 * 5 + 3] == 5);
  CHECK(once.mesh.vertices.col(2).cwiseAbs().maxCoeff() == 0.0);
  // The boundary rule rounds the square's corners a little and never leaves it.
  CHECK(total_area(once.mesh) < 1.0);
  CHECK(total_area(once.mesh) > 0.95);
  CHECK(once.mesh.vertices.leftCols(2).minCoeff() >= 0.0);
  CHECK(once.mesh.vertices.leftCols(2).maxCoeff() <= 1.0);
  for (const auto& n : face_normals(once.mesh)) CHECK(n.z() == Approx(1.0));
}

TEST_CASE("Loop subdivision of a sphere shrinks toward its limit surface", "[mesh][subdivision]") {
  const TriangleMesh sphere = make_icosphere(1.0, 1);
  const LoopSubdivision twice = loop_subdivide(loop_subdivide(sphere).mesh);
  CHECK(twice.mesh.num_vertices() == 2 + 10 * 16 * 4);  // icosphere vertex count at level 3
  CHECK(signed_volume(twice.mesh) > 0.0);
  for (int v = 0; v < twice.mesh.num_vertices(); ++v) {
    CHECK(twice.mesh.vertex(v).norm() < 1.0);
    CHECK(twice.mesh.vertex(v).norm() > 0.85);
  }
}
