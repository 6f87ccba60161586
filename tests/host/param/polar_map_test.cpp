#include <catch2/catch.hpp>

#include "host/param/polar_map.hpp"
#include "tests/host/patch/patch_test_support.hpp"

using namespace patchseg;
using test::kGeometryTolerance;

TEST_CASE("the polar map of a planar patch is the plane scaled by 1 / r_p", "[param]") {
  const TriangleMesh mesh = make_plane_grid(10, 10, 1.0, 1.0, 0.3, 4);
  const MeshTopology topology = build_topology(mesh);
  const int center = 5 * 11 + 4;
  const double radius = 0.25;
  const LocalPatch patch = test::planar_patch(mesh, topology, center, radius);
  PlanarMap map;
  geodesic_polar_map(patch, map);
  CHECK(map.kind == PatchMapKind::kPolar);
  CHECK(map.flipped_faces == 0);
  CHECK(map.faces == patch.mesh.faces);
  // Angle 0 is the first edge of the centre's lowest face.
  int first = 0, corner = -1;
  for (; corner < 0; ++first)
    for (int k = 0; k < 3; ++k)
      if (patch.mesh.faces(first, k) == 0) corner = k;
  --first;
  const Eigen::Vector3d c = mesh.vertex(center);
  const Eigen::Vector3d e1 = (patch.mesh.vertex(patch.mesh.faces(first, (corner + 1) % 3)) - c).normalized();
  const Eigen::Vector3d e2 = Eigen::Vector3d::UnitZ().cross(e1);
  for (int v = 0; v < patch.mesh.num_vertices(); ++v) {
    const Eigen::Vector3d d = patch.mesh.vertex(v) - c;
    CHECK((map.uv[v] - Eigen::Vector2d(d.dot(e1), d.dot(e2)) / radius).norm() < kGeometryTolerance);
  }
}

TEST_CASE("the polar map rescales a cone angle to a full turn", "[param]") {
  LocalPatch patch;
  patch.radius = 2.0;
  patch.total_angle = std::numbers::pi;  // a cone point of angle pi
  patch.mesh.vertices = Positions::Zero(3, 3);
  patch.mesh.faces.resize(1, 3);
  patch.mesh.faces << 0, 1, 2;
  patch.distance = VertexData<double>(std::vector<double>{0.0, 1.0, 4.0});
  patch.source_angle = VertexData<double>(std::vector<double>{std::nan(""), 0.25 * std::numbers::pi, std::nan("")});
  PlanarMap map;
  geodesic_polar_map(patch, map);
  CHECK(map.uv[0].norm() == 0.0);
  CHECK((map.uv[1] - Eigen::Vector2d(0.0, 0.5)).norm() < kGeometryTolerance);  // angle pi/2, rho 1/2
  CHECK_FALSE(map.uv[2].allFinite());                                          // no direction: undefined
}
