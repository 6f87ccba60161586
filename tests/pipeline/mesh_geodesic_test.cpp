// Geodesics from a vertex of a file's mesh: Euclidean on a plane, and a
// source past the mesh's end refused as a usage error naming the file.

#include "pipeline/mesh_geodesic.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "host/core/error.hpp"

using namespace patchseg;

namespace mesh_geodesic_test {

// An n x n grid of unit spacing in the z = 0 plane, two triangles a cell.
ValidatedMesh planar_grid(int n) {
  PolygonSoup soup;
  for (int row = 0; row < n; ++row)
    for (int col = 0; col < n; ++col) soup.points.emplace_back(col, row, 0.0);
  for (int row = 0; row + 1 < n; ++row) {
    for (int col = 0; col + 1 < n; ++col) {
      const int a = row * n + col;
      soup.polygons.push_back({a, a + 1, a + n + 1});
      soup.polygons.push_back({a, a + n + 1, a + n});
    }
  }
  return validate_mesh(soup, "grid.obj");
}

}  // namespace mesh_geodesic_test

TEST_CASE("mesh_geodesic: on a plane the distances are Euclidean", "[pipeline][mesh_geodesic]") {
  const ValidatedMesh grid = mesh_geodesic_test::planar_grid(7);
  const int source = 24;  // the centre
  const GeodesicResult result = pipeline::mesh_geodesic(grid, source);
  REQUIRE(result.distance.size() == 49);
  for (int v = 0; v < 49; ++v)
    CHECK(result.distance[v] == Approx((grid.input.vertex(v) - grid.input.vertex(source)).norm()).margin(1e-12));
}

TEST_CASE("mesh_geodesic: a radius leaves the vertices past it unreached", "[pipeline][mesh_geodesic]") {
  const ValidatedMesh grid = mesh_geodesic_test::planar_grid(7);
  GeodesicOptions options;
  options.max_distance = 2.0;
  const GeodesicResult result = pipeline::mesh_geodesic(grid, 0, options);
  CHECK(result.distance[1] == Approx(1.0));
  CHECK(std::isinf(result.distance[48]));  // (6, 6): 8.5 away
}

TEST_CASE("mesh_geodesic: a source past the end is a usage error naming the file", "[pipeline][mesh_geodesic]") {
  const ValidatedMesh grid = mesh_geodesic_test::planar_grid(3);
  CHECK_THROWS_AS(pipeline::mesh_geodesic(grid, -1), UsageError);
  CHECK_THROWS_WITH(pipeline::mesh_geodesic(grid, 9),
                    "--source 9 is not a vertex of grid.obj, which has 9 vertices (numbered 0 to 8)");
}
