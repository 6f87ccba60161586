#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_primitives.hpp"

using namespace patchseg;

TEST_CASE("primitives have their analytic areas and face outward", "[mesh][primitives]") {
  const TriangleMesh plane = make_plane_grid(8, 5, 2.0, 3.0, 0.25, 7);
  CHECK(total_area(plane) == Approx(6.0));
  for (const auto& n : face_normals(plane)) CHECK(n.z() == Approx(1.0));

  const TriangleMesh sphere = make_icosphere(2.0, 4);
  CHECK(total_area(sphere) == Approx(4.0 * std::numbers::pi * 4.0).epsilon(0.01));
  CHECK(signed_volume(sphere) == Approx(4.0 / 3.0 * std::numbers::pi * 8.0).epsilon(0.01));
  for (int v = 0; v < sphere.num_vertices(); ++v) CHECK(sphere.vertex(v).norm() == Approx(2.0));

  const TriangleMesh tube = make_cylinder(1.0, 2.0, 64, 4);
  CHECK(total_area(tube) == Approx(2.0 * std::numbers::pi * 2.0).epsilon(0.01));
  const auto normals = face_normals(tube);
  for (int f = 0; f < tube.num_faces(); ++f) {
    const Eigen::Vector3d c =
        (tube.vertex(tube.faces(f, 0)) + tube.vertex(tube.faces(f, 1)) + tube.vertex(tube.faces(f, 2))) / 3.0;
    CHECK(normals[f].dot(Eigen::Vector3d(c.x(), c.y(), 0.0)) > 0.0);
  }

  const double half_angle = 0.4, slant = 3.0;
  const TriangleMesh cone = make_cone(half_angle, slant, 128, 6);
  CHECK(total_area(cone) == Approx(std::numbers::pi * slant * slant * std::sin(half_angle)).epsilon(0.01));
  const auto cone_normals = face_normals(cone);
  for (int f = 0; f < cone.num_faces(); ++f) CHECK(cone_normals[f].z() < 0.0);  // outward, away from the axis
}

TEST_CASE("invalid primitive parameters are refused", "[mesh][primitives]") {
  CHECK_THROWS(make_plane_grid(0, 1, 1.0, 1.0));
  CHECK_THROWS(make_cylinder(1.0, 1.0, 2, 1));
  CHECK_THROWS(make_icosphere(-1.0, 1));
}
