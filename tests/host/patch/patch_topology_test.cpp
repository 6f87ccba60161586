#include <catch2/catch.hpp>

#include <algorithm>

#include "host/patch/patch_topology.hpp"
#include "tests/host/patch/patch_test_support.hpp"

using namespace patchseg;

namespace {

// Keeps the faces of `mesh` for which keep(f) holds.
template <typename Keep>
TriangleMesh keep_faces(const TriangleMesh& mesh, Keep keep) {
  TriangleMesh out;
  out.vertices = mesh.vertices;
  std::vector<int> kept;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (keep(f)) kept.push_back(f);
  out.faces.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) out.faces.row(i) = mesh.faces.row(kept[i]);
  return out;
}

Eigen::Vector3d centroid(const TriangleMesh& mesh, int f) {
  return (mesh.vertex(mesh.faces(f, 0)) + mesh.vertex(mesh.faces(f, 1)) + mesh.vertex(mesh.faces(f, 2))) / 3.0;
}

}  // namespace

TEST_CASE("a planar patch is a disk with one counter-clockwise boundary loop", "[patch]") {
  const TriangleMesh mesh = make_plane_grid(10, 10, 1.0, 1.0, 0.3, 3);
  const MeshTopology topology = build_topology(mesh);
  const LocalPatch patch = test::planar_patch(mesh, topology, 5 * 11 + 5, 0.26);
  const PatchTopology topo = analyze_patch_topology(patch.mesh);
  CHECK(topo.manifold);
  CHECK(topo.components == 1);
  CHECK(topo.boundary_loops == 1);
  CHECK(topo.euler_characteristic() == 1);
  CHECK(topo.is_disk());
  REQUIRE(topo.loops.size() == 1);
  // Counter-clockwise seen from +z: positive signed area (shoelace).
  const std::vector<int>& loop = topo.loops[0];
  double area = 0.0;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const Eigen::Vector3d a = patch.mesh.vertex(loop[k]), b = patch.mesh.vertex(loop[(k + 1) % loop.size()]);
    area += a.x() * b.y() - a.y() * b.x();
  }
  CHECK(area > 0.0);
  // The centre is not on it.
  CHECK(std::find(loop.begin(), loop.end(), 0) == loop.end());
}

TEST_CASE("a patch with a hole is not a disk", "[patch]") {
  const TriangleMesh grid = make_plane_grid(10, 10, 1.0, 1.0);
  const Eigen::Vector3d hole(0.65, 0.55, 0.0);
  const TriangleMesh holed = keep_faces(grid, [&](int f) { return (centroid(grid, f) - hole).norm() > 0.08; });
  const PatchTopology topo = analyze_patch_topology(holed);
  CHECK(topo.manifold);
  CHECK(topo.components == 1);
  CHECK(topo.boundary_loops == 2);
  CHECK(topo.euler_characteristic() == 0);
  CHECK_FALSE(topo.is_disk());
}

TEST_CASE("a patch of two components is not a disk", "[patch]") {
  const TriangleMesh grid = make_plane_grid(10, 4, 1.0, 0.4);
  const TriangleMesh split = keep_faces(grid, [&](int f) { return std::abs(centroid(grid, f).x() - 0.5) > 0.1; });
  const PatchTopology topo = analyze_patch_topology(split);
  CHECK(topo.manifold);
  CHECK(topo.components == 2);
  CHECK(topo.boundary_loops == 2);
  CHECK(topo.euler_characteristic() == 2);
  CHECK_FALSE(topo.is_disk());
}

TEST_CASE("two triangles touching at a vertex are not a manifold disk", "[patch]") {
  TriangleMesh bowtie;
  bowtie.vertices.resize(5, 3);
  bowtie.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0;
  bowtie.faces.resize(2, 3);
  bowtie.faces << 0, 1, 2, 0, 3, 4;
  const PatchTopology topo = analyze_patch_topology(bowtie);
  CHECK(topo.euler_characteristic() == 1);  // Euler alone would call it a disk
  CHECK_FALSE(topo.manifold);
  CHECK_FALSE(topo.is_disk());
}

TEST_CASE("closed and annular surfaces are not disks", "[patch]") {
  const PatchTopology sphere = analyze_patch_topology(make_icosphere(1.0, 1));
  CHECK(sphere.manifold);
  CHECK(sphere.boundary_loops == 0);
  CHECK(sphere.euler_characteristic() == 2);
  CHECK_FALSE(sphere.is_disk());
  const PatchTopology tube = analyze_patch_topology(make_cylinder(1.0, 1.0, 12, 3));
  CHECK(tube.boundary_loops == 2);
  CHECK(tube.euler_characteristic() == 0);
  CHECK_FALSE(tube.is_disk());
}

TEST_CASE("an inconsistently oriented face makes a patch non-manifold", "[patch]") {
  TriangleMesh mesh = make_plane_grid(2, 2, 1.0, 1.0);
  std::swap(mesh.faces(3, 1), mesh.faces(3, 2));
  CHECK_FALSE(analyze_patch_topology(mesh).manifold);
}
