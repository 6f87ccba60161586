// The nearest point of a surface: the triangle's Voronoi regions on analytic
// cases, degenerate triangles, and the hierarchy against a search of every
// triangle.

#include "host/mesh/closest_surface_point.hpp"

#include <catch2/catch.hpp>
#include <limits>
#include <random>

#include "host/core/error.hpp"
#include "host/mesh/mannequin.hpp"

using namespace patchseg;

namespace {

const Eigen::Vector3d kA(0, 0, 0), kB(1, 0, 0), kC(0, 1, 0);

void check_weights(const Eigen::Vector3d& p, const Eigen::Vector3d& want) {
  INFO("query " << p.transpose());
  const Eigen::Vector3d got = closest_point_barycentric(p, kA, kB, kC);
  CHECK((got - want).norm() == Approx(0).margin(1e-12));
}

}  // namespace

TEST_CASE("closest point of a triangle in each Voronoi region", "[mesh][closest]") {
  check_weights({0.2, 0.3, 5}, {0.5, 0.2, 0.3});      // above the interior: the foot of the perpendicular
  check_weights({-1, -1, 0}, {1, 0, 0});              // beyond corner a
  check_weights({2, -0.5, 0.3}, {0, 1, 0});           // beyond corner b
  check_weights({-0.2, 3, -1}, {0, 0, 1});            // beyond corner c
  check_weights({0.5, -1, 0}, {0.5, 0.5, 0});         // below edge ab
  check_weights({-2, 0.25, 0}, {0.75, 0, 0.25});      // left of edge ac
  check_weights({1, 1, 2}, {0, 0.5, 0.5});            // beyond edge bc
  check_weights({0.25, 0.25, 0}, {0.5, 0.25, 0.25});  // in the triangle
}

TEST_CASE("a degenerate triangle gives the nearest point of its edges", "[mesh][closest]") {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(2, 0, 0), p(1.5, 1, 0);
  const Eigen::Vector3d w = closest_point_barycentric(p, a, b, c);
  CHECK(w.sum() == Approx(1));
  CHECK(w.minCoeff() >= 0);
  CHECK((w[0] * a + w[1] * b + w[2] * c - Eigen::Vector3d(1.5, 0, 0)).norm() == Approx(0).margin(1e-12));
  const Eigen::Vector3d q(7, 7, 7);
  const Eigen::Vector3d point = closest_point_barycentric(p, q, q, q);
  CHECK(point.sum() == Approx(1));  // all three corners at one point
}

TEST_CASE("the hierarchy finds the nearest point that every triangle's test finds", "[mesh][closest]") {
  MannequinOptions options;
  options.cell_size = 0.1;
  const TriangleMesh mesh = make_mannequin(options).mesh;
  const ClosestSurfacePoint surface(mesh);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-1.5, 2.5);
  for (int query = 0; query < 300; ++query) {
    const Eigen::Vector3d p(coordinate(random), coordinate(random), coordinate(random));
    double best = std::numeric_limits<double>::infinity();
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const Eigen::Vector3d a = mesh.vertex(mesh.faces(f, 0)), b = mesh.vertex(mesh.faces(f, 1)),
                            c = mesh.vertex(mesh.faces(f, 2));
      const Eigen::Vector3d w = closest_point_barycentric(p, a, b, c);
      best = std::min(best, (w[0] * a + w[1] * b + w[2] * c - p).squaredNorm());
    }
    const SurfacePoint found = surface.nearest(p);
    REQUIRE(found.face >= 0);
    CHECK(found.squared_distance == Approx(best).epsilon(1e-12));
    // The reported point is on the reported face, at the reported distance.
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) point += found.barycentric[k] * mesh.vertex(mesh.faces(found.face, k));
    CHECK((point - p).squaredNorm() == Approx(found.squared_distance).epsilon(1e-9));
  }
  CHECK_THROWS_AS(ClosestSurfacePoint(TriangleMesh{}), Error);
}
