#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "host/core/error.hpp"
#include "host/raster/cl_raster.hpp"
#include "host/raster/reference_raster.hpp"
#include "tests/support/cl_test_device.hpp"

using patchseg::ClRasterizer;
using patchseg::ClRasterOptions;
using patchseg::GridMaps;
using patchseg::RasterDescriptors;

namespace {

// Relative tolerance of the float fallback (devices without cl_khr_fp64).
constexpr float kFloatRasterTolerance = 1e-6f;

// Random maps: about a quarter of the cells empty, the others a random
// triangle with positive weights summing to 1 (up to rounding).
GridMaps random_maps(int num_grids, int resolution, int num_vertices, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> vertex(0, num_vertices - 1);
  std::uniform_real_distribution<float> unit(0.05f, 1.0f);
  std::uniform_int_distribution<int> quarter(0, 3);
  GridMaps maps;
  maps.resolution = resolution;
  maps.num_grids = num_grids;
  const std::size_t corners = static_cast<std::size_t>(num_grids) * maps.cells_per_grid() * 3;
  maps.cell_vertices.assign(corners, -1);
  maps.cell_weights.assign(corners, 0.0f);
  for (std::size_t corner = 0; corner < corners; corner += 3) {
    if (quarter(rng) == 0) continue;
    const float a = unit(rng), b = unit(rng), c = unit(rng);
    const float sum = a + b + c;
    const float w[3] = {a / sum, b / sum, c / sum};
    for (int k = 0; k < 3; ++k) {
      maps.cell_vertices[corner + k] = vertex(rng);
      maps.cell_weights[corner + k] = w[k];
    }
  }
  maps.center_vertex.assign(num_grids, 0);
  return maps;
}

RasterDescriptors random_descriptors(int num_vertices, int channels, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-3.0f, 3.0f);
  RasterDescriptors d(num_vertices, channels);
  for (int v = 0; v < num_vertices; ++v)
    for (int c = 0; c < channels; ++c) d(v, c) = value(rng);
  return d;
}

void check_matches_reference(ClRasterizer& raster, const GridMaps& maps, const RasterDescriptors& d) {
  const std::vector<float> got = raster.rasterize(maps, d);
  const std::vector<float> want =
      patchseg::reference_raster(maps, std::span<const float>(d.data(), d.size()), static_cast<int>(d.cols()));
  REQUIRE(got.size() == want.size());
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const bool ok = raster.exact() ? got[i] == want[i]
                                   : std::abs(got[i] - want[i]) <= kFloatRasterTolerance * (1 + std::abs(want[i]));
    if (!ok && mismatches++ < 5) {
      UNSCOPED_INFO("element " << i << ": device " << got[i] << " reference " << want[i]);
    }
  }
  CHECK(mismatches == 0);
}

}  // namespace

TEST_CASE("OpenCL raster equals the reference rasterizer", "[raster][cl]") {
  auto& ctx = patchseg::testing::cl_test_device();
  ClRasterizer raster(ctx);
  struct Case {
    int grids, resolution, vertices, channels;
  };
  for (const Case& c : {Case{1, 1, 3, 1}, Case{7, 5, 11, 31}, Case{3, 32, 97, 31}, Case{13, 7, 5, 2}}) {
    INFO("N = " << c.grids << " R = " << c.resolution << " #V = " << c.vertices << " C = " << c.channels
                << " exact = " << raster.exact());
    const GridMaps maps = random_maps(c.grids, c.resolution, c.vertices, 17u + c.grids);
    check_matches_reference(raster, maps, random_descriptors(c.vertices, c.channels, 5u + c.channels));
    CHECK(raster.last_chunk_count() == 1);
  }
}

TEST_CASE("OpenCL raster in chunks gives the same tensor", "[raster][cl]") {
  auto& ctx = patchseg::testing::cl_test_device();
  const int grids = 7, resolution = 6, channels = 5, vertices = 23;
  const GridMaps maps = random_maps(grids, resolution, vertices, 3u);
  const RasterDescriptors d = random_descriptors(vertices, channels, 4u);
  ClRasterizer whole(ctx);
  const std::vector<float> expected = whole.rasterize(maps, d);
  const std::size_t per_grid = resolution * resolution * (channels * 4 + 3 * 8);
  ClRasterizer chunked(ctx, ClRasterOptions{2 * per_grid + 1});  // two grids per launch
  CHECK(chunked.grids_per_chunk(resolution, channels, 0) == 2);
  CHECK(chunked.rasterize(maps, d) == expected);
  CHECK(chunked.last_chunk_count() == 4);
  ClRasterizer tiny(ctx, ClRasterOptions{per_grid - 1});
  CHECK_THROWS_AS(tiny.rasterize(maps, d), patchseg::DeviceError);
}

TEST_CASE("OpenCL raster: analytic cells", "[raster][cl]") {
  auto& ctx = patchseg::testing::cl_test_device();
  // Two cells: one interpolating vertices 0 1 2 with weights 1/4 1/4 1/2
  // (exact in binary), one empty.
  GridMaps maps;
  maps.resolution = 1;
  maps.num_grids = 2;
  maps.cell_vertices = {0, 1, 2, -1, -1, -1};
  maps.cell_weights = {0.25f, 0.25f, 0.5f, 0.0f, 0.0f, 0.0f};
  maps.center_vertex = {0, 1};
  RasterDescriptors d(3, 2);
  d << 4.0f, -8.0f,  //
      8.0f, 16.0f,   //
      2.0f, 0.0f;
  ClRasterizer raster(ctx);
  const std::vector<float> out = raster.rasterize(maps, d);
  // grid 0: channel 0 = 1 + 2 + 1, channel 1 = -2 + 4 + 0; grid 1 empty.
  CHECK(out == std::vector<float>{4.0f, 2.0f, 0.0f, 0.0f});
}

TEST_CASE("OpenCL raster rejects inconsistent maps", "[raster][cl]") {
  auto& ctx = patchseg::testing::cl_test_device();
  ClRasterizer raster(ctx);
  GridMaps maps = random_maps(2, 3, 4, 9u);
  const RasterDescriptors d = random_descriptors(4, 3, 1u);
  GridMaps bad_index = maps;
  bad_index.cell_vertices[4] = 4;  // #V is 4
  bad_index.cell_vertices[3] = 0;
  bad_index.cell_vertices[5] = 0;
  CHECK_THROWS_AS(raster.rasterize(bad_index, d), patchseg::Error);
  GridMaps short_maps = maps;
  short_maps.cell_weights.pop_back();
  CHECK_THROWS_AS(raster.rasterize(short_maps, d), patchseg::Error);
  GridMaps half_empty = maps;
  half_empty.cell_vertices[0] = -1;
  half_empty.cell_vertices[1] = 2;
  half_empty.cell_vertices[2] = 2;
  CHECK_THROWS_AS(raster.rasterize(half_empty, d), patchseg::Error);
}
