#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "host/core/error.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "tests/host/patch/patch_test_support.hpp"

using namespace patchseg;

TEST_CASE("patch_radius is sqrt(area / m)", "[patch]") {
  CHECK(patch_radius(1000.0) == Approx(1.0));
  PatchOptions options;
  options.area_divisor = 50.0;
  CHECK(patch_radius(200.0, options) == Approx(2.0));
  CHECK_THROWS_AS(patch_radius(0.0), Error);
  options.area_divisor = -1.0;
  CHECK_THROWS_AS(patch_radius(1.0, options), Error);
}

TEST_CASE("a planar patch holds the vertices within r_p and their closed star", "[patch]") {
  const TriangleMesh mesh = make_plane_grid(12, 12, 1.0, 1.0, 0.3, 7);
  const MeshTopology topology = build_topology(mesh);
  const int center = 6 * 13 + 6;
  const double radius = 0.23;
  const LocalPatch patch = test::planar_patch(mesh, topology, center, radius);

  REQUIRE(patch.center_vertex == center);
  CHECK(patch.mesh_vertex[0] == center);
  CHECK(patch.distance[0] == 0.0);
  CHECK(patch.radius == radius);
  CHECK(patch.total_angle == Approx(2.0 * std::numbers::pi));

  std::set<int> inside;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if ((mesh.vertex(v) - mesh.vertex(center)).norm() < radius) inside.insert(v);
  std::set<int> star_faces;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (inside.count(mesh.faces(f, k))) star_faces.insert(f);
  CHECK(patch.num_inside() == static_cast<int>(inside.size()));
  REQUIRE(patch.mesh.num_faces() == static_cast<int>(star_faces.size()));
  CHECK(std::set<int>(patch.mesh_face.begin(), patch.mesh_face.end()) == star_faces);
  CHECK(std::is_sorted(patch.mesh_face.begin(), patch.mesh_face.end()));
  // Local faces are the mesh faces renumbered, in the same corner order.
  for (int f = 0; f < patch.mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int local = patch.mesh.faces(f, k);
      CHECK(patch.mesh_vertex[local] == mesh.faces(patch.mesh_face[f], k));
      CHECK((patch.mesh.vertex(local) - mesh.vertex(patch.mesh_vertex[local])).norm() == 0.0);
    }
  // Every local vertex with d < r_p is one of the inside vertices, the rest are the ring.
  for (int i = 0; i < patch.mesh.num_vertices(); ++i)
    CHECK((patch.distance[i] < radius) == (inside.count(patch.mesh_vertex[i]) == 1));
}

TEST_CASE("patch_geodesic_reach covers the outer ring", "[patch]") {
  const TriangleMesh mesh = make_plane_grid(4, 2, 4.0, 1.0);
  const MeshTopology topology = build_topology(mesh);
  // Cells are 1 by 0.5; the longest edge is their diagonal.
  CHECK(patch_geodesic_reach(mesh, topology, 0.5) == Approx(0.5 + std::sqrt(1.25)).epsilon(1e-8));
}

TEST_CASE("extract_patch rejects a result of another mesh", "[patch]") {
  const TriangleMesh mesh = make_plane_grid(2, 2, 1.0, 1.0);
  const MeshTopology topology = build_topology(mesh);
  GeodesicResult result;
  result.source = 0;
  result.distance = VertexData<double>(3, 0.0);
  LocalPatch patch;
  std::vector<int> scratch;
  CHECK_THROWS_AS(extract_patch(mesh, topology, result, 0.5, patch, scratch), Error);
}
