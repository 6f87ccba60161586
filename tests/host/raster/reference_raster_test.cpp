#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "host/core/error.hpp"
#include "host/grid_maps/grid_map_builder.hpp"
#include "host/raster/reference_raster.hpp"
#include "tests/host/patch/patch_test_support.hpp"

using namespace patchseg;
using test::kFloatTolerance;

TEST_CASE("the reference raster reproduces a linear descriptor inside covered cells", "[raster]") {
  // A jittered grid over [-0.2, 1.2] x [-0.9, 0.9] mapped by the identity covers
  // the right part of the grid only; two grids: the map and its rotation by 90 degrees.
  const TriangleMesh mesh = make_plane_grid(9, 9, 1.4, 1.8, 0.35, 3);
  PlanarMap map;
  map.faces = mesh.faces;
  map.uv = VertexData<Eigen::Vector2d>(mesh.num_vertices());
  VertexData<int> ids(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    map.uv[v] = mesh.vertex(v).head<2>() - Eigen::Vector2d(0.2, 0.9);
    ids[v] = v;
  }
  const int r = 16, channels = 3;
  GridOptions options;
  options.resolution = r;
  GridMaps maps = make_empty_grid_maps(2, r);
  const std::size_t stride = maps.cells_per_grid() * 3;
  rasterize_grid_cells(map, ids, options, std::span(maps.cell_vertices).subspan(0, stride),
                       std::span(maps.cell_weights).subspan(0, stride));
  rotate_planar_map(map, 0.5 * std::numbers::pi);
  rasterize_grid_cells(map, ids, options, std::span(maps.cell_vertices).subspan(stride, stride),
                       std::span(maps.cell_weights).subspan(stride, stride));
  maps.center_vertex = {0, 1};

  // Channel c is a_c x + b_c y + d_c of the vertex's (unrotated) position.
  const double a[channels] = {1.0, -2.0, 0.5}, b[channels] = {0.5, 3.0, 0.0}, d[channels] = {0.0, 1.0, -4.0};
  std::vector<float> descriptors(static_cast<std::size_t>(mesh.num_vertices()) * channels);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    for (int c = 0; c < channels; ++c)
      descriptors[v * channels + c] = static_cast<float>(a[c] * mesh.vertex(v).x() + b[c] * mesh.vertex(v).y() + d[c]);
  const std::vector<float> out = reference_raster(maps, descriptors, channels);
  REQUIRE(out.size() == 2u * channels * r * r);
  int covered = 0, empty = 0;
  for (int g = 0; g < 2; ++g)
    for (int row = 0; row < r; ++row)
      for (int col = 0; col < r; ++col) {
        const bool filled = maps.cell_vertices[(static_cast<std::size_t>(g) * r * r + row * r + col) * 3] >= 0;
        // The cell centre in the unrotated map, then in mesh coordinates.
        Eigen::Vector2d p = grid_cell_center(r, row, col);
        if (g == 1) p = Eigen::Vector2d(p.y(), -p.x());
        const Eigen::Vector2d q = p + Eigen::Vector2d(0.2, 0.9);
        const double margin = std::min({q.x(), 1.4 - q.x(), q.y(), 1.8 - q.y()});
        if (std::abs(margin) > 1e-6) CHECK(filled == (margin > 0.0));
        for (int c = 0; c < channels; ++c) {
          const float value = out[((static_cast<std::size_t>(g) * channels + c) * r + row) * r + col];
          if (filled)
            CHECK(value == Approx(a[c] * q.x() + b[c] * q.y() + d[c]).margin(kFloatTolerance * 10));
          else
            CHECK(value == 0.0f);
        }
        (filled ? covered : empty)++;
      }
  CHECK(covered > 0);
  CHECK(empty > 0);
}

TEST_CASE("the reference raster checks its inputs", "[raster]") {
  GridMaps maps = make_empty_grid_maps(1, 2);
  maps.cell_vertices[0] = 5;
  maps.cell_vertices[1] = 0;
  maps.cell_vertices[2] = 1;
  maps.cell_weights[0] = 1.0f;
  const std::vector<float> two_vertices(4, 1.0f);
  CHECK_THROWS_AS(reference_raster(maps, two_vertices, 2), Error);                 // vertex 5 of 2
  CHECK_THROWS_AS(reference_raster(maps, std::vector<float>(5, 1.0f), 2), Error);  // not #V x C
  maps.cell_vertices[0] = 1;
  const std::vector<float> out = reference_raster(maps, two_vertices, 2);
  CHECK(out.size() == 2u * 4u);
  CHECK(out[0] == 1.0f);  // channel 0, cell (0, 0)
  CHECK(out[1] == 0.0f);  // channel 0, cell (0, 1): empty
}
