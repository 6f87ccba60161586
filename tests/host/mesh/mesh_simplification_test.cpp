#include "host/mesh/mesh_simplification.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <vector>

#include "host/core/error.hpp"
#include "host/mesh/mannequin.hpp"
#include "host/mesh/mesh_geometry.hpp"

using namespace patchseg;

TEST_CASE("simplification keeps the surface and sends every vertex to a nearby survivor", "[mesh][simplification]") {
  const Mannequin figure = make_mannequin({.seed = 4, .cell_size = 0.04});
  const TriangleMesh& mesh = figure.mesh;
  const int target = mesh.num_vertices() / 5;
  const MeshSimplification s = simplify_mesh(mesh, target);
  REQUIRE(s.mesh.num_vertices() <= target);
  CHECK(s.mesh.num_vertices() >= target - 2);
  CHECK(s.mesh.num_faces() > 0);
  CHECK(total_area(s.mesh) == Approx(total_area(mesh)).epsilon(0.05));
  REQUIRE(s.representative.size() == static_cast<std::size_t>(mesh.num_vertices()));
  // Survivors keep their positions; the representative of a removed vertex
  // lies within a few edge lengths of it, and carries its body part almost always.
  int same_part = 0;
  // The longest edge at each simplified vertex: a removed vertex lies within
  // about its representative's 2-ring (not 1: where collapses flattened a
  // protrusion, its tip is farther from the new surface than an edge).
  std::vector<double> longest(s.mesh.num_vertices(), 0.0);
  for (int f = 0; f < s.mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = s.mesh.faces(f, k), b = s.mesh.faces(f, (k + 1) % 3);
      const double length = (s.mesh.vertex(a) - s.mesh.vertex(b)).norm();
      longest[a] = std::max(longest[a], length);
      longest[b] = std::max(longest[b], length);
    }
  double worst = 0.0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const int r = s.representative[v];
    REQUIRE(r >= 0);
    REQUIRE(r < s.mesh.num_vertices());
    worst = std::max(worst, (s.mesh.vertex(r) - mesh.vertex(v)).norm() / longest[r]);
  }
  CHECK(worst <= 2.0);
  // Label transfer: the part of each vertex's representative (found by position).
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = s.mesh.vertex(s.representative[v]);
    int original = -1;
    for (int w = 0; w < mesh.num_vertices() && original < 0; ++w)
      if (mesh.vertex(w) == p) original = w;
    REQUIRE(original >= 0);
    same_part += figure.vertex_labels[original] == figure.vertex_labels[v];
  }
  CHECK(same_part > 0.9 * mesh.num_vertices());
  for (int f = 0; f < s.mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) CHECK(s.mesh.faces(f, k) < s.mesh.num_vertices());
}

TEST_CASE("simplifying to more vertices than the mesh has changes nothing", "[mesh][simplification]") {
  const Mannequin figure = make_mannequin({.seed = 1, .cell_size = 0.08});
  const MeshSimplification s = simplify_mesh(figure.mesh, figure.mesh.num_vertices() + 10);
  CHECK(s.mesh.vertices == figure.mesh.vertices);
  CHECK(s.mesh.num_faces() == figure.mesh.num_faces());
  for (int v = 0; v < figure.mesh.num_vertices(); ++v) CHECK(s.representative[v] == v);
  CHECK_THROWS_AS(simplify_mesh(figure.mesh, 3), Error);
}
