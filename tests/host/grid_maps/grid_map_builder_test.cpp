#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "host/core/error.hpp"
#include "host/grid_maps/grid_map_builder.hpp"
#include "tests/host/patch/patch_test_support.hpp"

using namespace patchseg;
using test::kFloatTolerance;
using test::kGeometryTolerance;

namespace {

// The map of a square triangulation of [-1, 1]^2 by n x n cells, each split
// along its diagonal from (i, j) to (i + 1, j + 1) (make_plane_grid's split),
// with the map equal to the plane coordinates. Mesh vertex of local v: 100 + v.
struct SquareMap {
  PlanarMap map;
  VertexData<int> mesh_vertex;
  int n;
};

SquareMap square_map(int n) {
  const TriangleMesh grid = make_plane_grid(n, n, 2.0, 2.0);
  SquareMap s;
  s.n = n;
  s.map.kind = PatchMapKind::kHarmonic;
  s.map.faces = grid.faces;
  s.map.uv = VertexData<Eigen::Vector2d>(grid.num_vertices());
  s.mesh_vertex = VertexData<int>(grid.num_vertices());
  for (int v = 0; v < grid.num_vertices(); ++v) {
    s.map.uv[v] = grid.vertex(v).head<2>() - Eigen::Vector2d(1.0, 1.0);
    s.mesh_vertex[v] = 100 + v;
  }
  return s;
}

}  // namespace

TEST_CASE("cell centres follow the GridMaps convention", "[raster]") {
  const double s = 1.0 / std::sqrt(2.0);
  CHECK((grid_cell_center(32, 0, 0) - Eigen::Vector2d(-s + s / 32, s - s / 32)).norm() < kGeometryTolerance);
  CHECK((grid_cell_center(32, 31, 31) - Eigen::Vector2d(s - s / 32, -s + s / 32)).norm() < kGeometryTolerance);
  // The grid's corners lie on the unit circle.
  CHECK((grid_cell_center(1, 0, 0)).norm() < kGeometryTolerance);
  CHECK((grid_cell_center(4, 0, 0) + Eigen::Vector2d(s, -s) * 0.75).norm() < kGeometryTolerance);
}

TEST_CASE("an axis-aligned square triangulation gives the known barycentrics", "[raster]") {
  for (int resolution : {32, 7}) {
    const SquareMap square = square_map(5);
    GridOptions options;
    options.resolution = resolution;
    GridMaps maps = make_empty_grid_maps(1, resolution);
    const int covered =
        rasterize_grid_cells(square.map, square.mesh_vertex, options, maps.cell_vertices, maps.cell_weights);
    CHECK(covered == resolution * resolution);  // the square contains the inscribed grid
    const double h = 2.0 / square.n;
    auto id = [&](int i, int j) { return 100 + j * (square.n + 1) + i; };
    for (int row = 0; row < resolution; ++row)
      for (int col = 0; col < resolution; ++col) {
        const Eigen::Vector2d p = grid_cell_center(resolution, row, col);
        const double gx = (p.x() + 1.0) / h, gy = (p.y() + 1.0) / h;
        const int i = static_cast<int>(std::floor(gx)), j = static_cast<int>(std::floor(gy));
        const double u = gx - i, v = gy - j;  // position in the square cell
        const std::size_t base = (static_cast<std::size_t>(row) * resolution + col) * 3;
        const int* got = maps.cell_vertices.data() + base;
        const float* w = maps.cell_weights.data() + base;
        INFO("resolution " << resolution << " row " << row << " col " << col);
        if (std::abs(u - v) < 1e-9) {
          // On the diagonal both triangles qualify; the weights agree.
          continue;
        }
        // Lower triangle (i,j), (i+1,j), (i+1,j+1): weights (1-u, u-v, v);
        // upper (i,j), (i+1,j+1), (i,j+1): (1-v, u, v-u).
        const bool lower = u > v;
        const int want[3] = {id(i, j), lower ? id(i + 1, j) : id(i + 1, j + 1),
                             lower ? id(i + 1, j + 1) : id(i, j + 1)};
        const double want_w[3] = {lower ? 1 - u : 1 - v, lower ? u - v : u, lower ? v : v - u};
        for (int k = 0; k < 3; ++k) {
          CHECK(got[k] == want[k]);
          CHECK(w[k] == Approx(want_w[k]).margin(kFloatTolerance));
        }
      }
  }
}

TEST_CASE("cells outside every triangle stay empty", "[raster]") {
  SquareMap square = square_map(4);
  // Keep only the quadrant x > 0, y > 0 by shifting the map: [0, 2]^2.
  for (Eigen::Vector2d& p : square.map.uv) p += Eigen::Vector2d(1.0, 1.0);
  GridMaps maps = make_empty_grid_maps(1, 32);
  const int covered = rasterize_grid_cells(square.map, square.mesh_vertex, {}, maps.cell_vertices, maps.cell_weights);
  CHECK(covered == 16 * 16);
  for (int row = 0; row < 32; ++row)
    for (int col = 0; col < 32; ++col) {
      const std::size_t base = (static_cast<std::size_t>(row) * 32 + col) * 3;
      const bool inside = row < 16 && col >= 16;  // +y is row 0, +x the last column
      CHECK((maps.cell_vertices[base] >= 0) == inside);
      if (!inside)
        for (int k = 0; k < 3; ++k) {
          CHECK(maps.cell_vertices[base + k] == -1);
          CHECK(maps.cell_weights[base + k] == 0.0f);
        }
      else
        CHECK(maps.cell_weights[base] + maps.cell_weights[base + 1] + maps.cell_weights[base + 2] ==
              Approx(1.0).margin(kFloatTolerance));
    }
}

TEST_CASE("triangles with an undefined corner or no area are skipped", "[raster]") {
  PlanarMap map;
  map.faces.resize(2, 3);
  map.faces << 0, 1, 2, 0, 2, 3;
  map.uv = VertexData<Eigen::Vector2d>(4);
  map.uv[0] = {-2, -2};
  map.uv[1] = {2, -2};
  map.uv[2] = {std::nan(""), 2};
  map.uv[3] = {-2, 2};
  const VertexData<int> ids(std::vector<int>{0, 1, 2, 3});
  GridMaps maps = make_empty_grid_maps(1, 8);
  GridOptions options;
  options.resolution = 8;
  CHECK(rasterize_grid_cells(map, ids, options, maps.cell_vertices, maps.cell_weights) == 0);
  map.uv[2] = {2, 2};
  map.uv[3] = {0, 0};  // now (0, 2, 3) is degenerate and (0, 1, 2) covers y <= x
  // Cell (r, c) has y <= x exactly when r + c >= 7: 64 - (1 + 2 + ... + 7) = 36 cells.
  CHECK(rasterize_grid_cells(map, ids, options, maps.cell_vertices, maps.cell_weights) == 36);
  CHECK_THROWS_AS(make_empty_grid_maps(1, 0), Error);
}
