#include <catch2/catch.hpp>

#include "host/core/error.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_primitives.hpp"
#include "host/mesh/mesh_stretch.hpp"

using namespace patchseg;

TEST_CASE("Stretch factors lie in the range and depend on the name and the seed only", "[mesh][stretch]") {
  const Eigen::Vector3d a = stretch_factors("faust__tr_reg_000", 0.2, 7);
  CHECK(a == stretch_factors("faust__tr_reg_000", 0.2, 7));
  CHECK(a != stretch_factors("faust__tr_reg_001", 0.2, 7));
  CHECK(a != stretch_factors("faust__tr_reg_000", 0.2, 8));
  CHECK(stretch_factors("faust__tr_reg_000", 0.0, 7) == Eigen::Vector3d::Ones());
  // Over many names the factors fill [0.8, 1.2] and never leave it.
  double low = 2.0, high = 0.0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d f = stretch_factors("mesh_" + std::to_string(i), 0.2, 1);
    low = std::min(low, f.minCoeff());
    high = std::max(high, f.maxCoeff());
  }
  CHECK(low >= 0.8);
  CHECK(low < 0.81);
  CHECK(high <= 1.2);
  CHECK(high > 1.19);
  CHECK_THROWS_AS(stretch_factors("m", 0.95, 1), Error);
  CHECK_THROWS_AS(stretch_factors("m", -0.1, 1), Error);
}

TEST_CASE("Stretching scales each axis and keeps the connectivity", "[mesh][stretch]") {
  const TriangleMesh box = make_plane_grid(4, 3, 1.0, 1.0, 0.0, 1);
  const TriangleMesh stretched = stretch_mesh(box, Eigen::Vector3d(2.0, 0.5, 3.0));
  CHECK(stretched.faces == box.faces);
  for (int v = 0; v < box.num_vertices(); ++v) {
    CHECK(stretched.vertex(v).x() == 2.0 * box.vertex(v).x());
    CHECK(stretched.vertex(v).y() == 0.5 * box.vertex(v).y());
  }
  // A flat unit square stretched by 2 x 0.5 keeps its area.
  CHECK(total_area(stretched) == Approx(total_area(box)));
  const TriangleMesh sphere = make_icosphere(1.0, 2);
  CHECK(signed_volume(stretch_mesh(sphere, Eigen::Vector3d(1.1, 0.9, 1.2))) ==
        Approx(1.1 * 0.9 * 1.2 * signed_volume(sphere)));
}
