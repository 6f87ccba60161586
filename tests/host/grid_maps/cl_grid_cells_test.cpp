#include "host/grid_maps/cl_grid_cells.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "host/core/error.hpp"
#include "host/raster/reference_raster.hpp"
#include "tests/support/cl_test_device.hpp"

using namespace patchseg;

namespace grid_cells_test {

// A random patch of `points` vertices in the grid's disk and a little beyond,
// its faces random triples (overlapping, so the lowest index must win),
// with a degenerate face, a face on a non-finite vertex, and the vertices
// numbered in the mesh from `first_mesh_vertex`.
struct CellsTestPatch {
  PlanarMap map;
  VertexData<int> mesh_vertex;
};

CellsTestPatch cells_test_patch(int points, int faces, int first_mesh_vertex, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coordinate(-1.1, 1.1);
  std::uniform_int_distribution<int> vertex(0, points - 1);
  CellsTestPatch patch;
  patch.map.uv = VertexData<Eigen::Vector2d>(static_cast<std::size_t>(points));
  patch.mesh_vertex = VertexData<int>(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) {
    patch.map.uv[i] = {coordinate(rng), coordinate(rng)};
    patch.mesh_vertex[i] = first_mesh_vertex + i;
  }
  if (points > 3) patch.map.uv[3].x() = std::numeric_limits<double>::quiet_NaN();
  patch.map.faces.resize(faces, 3);
  for (int f = 0; f < faces; ++f) patch.map.faces.row(f) << vertex(rng), vertex(rng), vertex(rng);
  if (faces > 1) patch.map.faces.row(1) << 0, 0, 1;  // zero area
  return patch;
}

}  // namespace grid_cells_test

using grid_cells_test::cells_test_patch;
using grid_cells_test::CellsTestPatch;

TEST_CASE("device grid cells equal the host rasterizer bit for bit", "[raster][grid_maps][cl]") {
  patchseg::cl::DeviceContext& device = testing::cl_test_device();
  const int resolution = GENERATE(32, 7);
  GridOptions options;
  options.resolution = resolution;
  ClGridCells cells(device, options);
  // Patches of 1, prime and larger sizes, and one without faces.
  const int sizes[][2] = {{3, 1}, {7, 5}, {40, 60}, {5, 0}, {101, 180}};
  MappedPatches patches;
  GridMaps want = make_empty_grid_maps(5, resolution);
  const std::size_t stride = want.cells_per_grid() * 3;
  int mesh_vertices = 0;
  for (int p = 0; p < 5; ++p) {
    const CellsTestPatch patch = cells_test_patch(sizes[p][0], sizes[p][1], mesh_vertices, 70 + p);
    mesh_vertices += sizes[p][0];
    patches.append(patch.map, patch.mesh_vertex);
    rasterize_grid_cells(patch.map, patch.mesh_vertex, options,
                         std::span<std::int32_t>(want.cell_vertices.data() + p * stride, stride),
                         std::span<float>(want.cell_weights.data() + p * stride, stride));
  }
  const GridMaps got = cells.rasterize(patches);
  CHECK(got.cell_vertices == want.cell_vertices);
  CHECK(got.cell_weights == want.cell_weights);  // bit-equal, not close
  CHECK(std::count(want.cell_vertices.begin(), want.cell_vertices.end(), -1) > 0);

  // Fused with the descriptors: the network input of the host's maps.
  std::vector<float> descriptors(static_cast<std::size_t>(mesh_vertices) * 3);
  for (std::size_t i = 0; i < descriptors.size(); ++i) descriptors[i] = std::sin(0.37 * static_cast<double>(i));
  ClRasterizer raster(device);
  raster.set_descriptors(descriptors, 3);
  patchseg::cl::Buffer<float> out;
  cells.rasterize_descriptors(patches, raster, out);
  std::vector<float> fused(static_cast<std::size_t>(5) * 3 * want.cells_per_grid());
  out.read(fused.data(), fused.size());
  const std::vector<float> reference = reference_raster(want, descriptors, 3);
  if (raster.exact()) {
    CHECK(fused == reference);
  } else {
    for (std::size_t i = 0; i < fused.size(); ++i) CHECK(fused[i] == Approx(reference[i]).epsilon(1e-6).margin(1e-6));
  }
}

TEST_CASE("device grid cells reject inconsistent patches", "[raster][grid_maps][cl]") {
  ClGridCells cells(testing::cl_test_device());
  MappedPatches patches;
  const CellsTestPatch patch = cells_test_patch(4, 2, 0, 1);
  patches.append(patch.map, patch.mesh_vertex);
  MappedPatches bad_face = patches;
  bad_face.faces[0] = 4;
  CHECK_THROWS_WITH(cells.rasterize(bad_face), Catch::Contains("names vertex 4 of its 4"));
  MappedPatches bad_offsets = patches;
  bad_offsets.vertex_offsets.back() = 3;
  CHECK_THROWS_WITH(cells.rasterize(bad_offsets), Catch::Contains("disagree with the offsets"));
  ClRasterizer raster(testing::cl_test_device());
  raster.set_descriptors(std::vector<float>(3, 1.0f), 1);
  patchseg::cl::Buffer<float> out;
  CHECK_THROWS_WITH(cells.rasterize_descriptors(patches, raster, out), Catch::Contains("outside the descriptors' 3"));
  CHECK(cells.rasterize(MappedPatches{}).num_grids == 0);
}
