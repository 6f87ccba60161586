// A mesh's inputs to the network (pipeline/mesh_inputs.hpp): the grid maps
// of vertex ranges are those of the whole mesh, and the one-call form equals
// the builder's parts.

#include "pipeline/mesh_inputs.hpp"

#include <algorithm>
#include <catch2/catch.hpp>

#include "host/core/error.hpp"
#include "host/mesh/mannequin.hpp"

using namespace patchseg;
using namespace patchseg::pipeline;

TEST_CASE("grids of vertex ranges equal the grids of the whole mesh", "[pipeline][mesh_inputs]") {
  MannequinOptions m;
  m.cell_size = 0.12;
  const Mannequin figure = make_mannequin(m);
  MeshInputOptions options;
  options.grids.patch.area_divisor = 50;
  options.grids.grid.resolution = 8;
  const MeshInputBuilder builder(figure.mesh, options);
  const GridMaps all = builder.grids(0, figure.mesh.num_vertices());
  const int first = 17, count = 40;
  const GridMaps part = builder.grids(first, count);
  const std::size_t stride = all.cells_per_grid() * 3;
  REQUIRE(part.num_grids == count);
  for (int g = 0; g < count; ++g) {
    CHECK(part.center_vertex[g] == first + g);
    CHECK(std::equal(part.cell_vertices.begin() + g * stride, part.cell_vertices.begin() + (g + 1) * stride,
                     all.cell_vertices.begin() + (first + g) * stride));
    CHECK(std::equal(part.cell_weights.begin() + g * stride, part.cell_weights.begin() + (g + 1) * stride,
                     all.cell_weights.begin() + (first + g) * stride));
  }
  CHECK_THROWS_AS(builder.grids(figure.mesh.num_vertices() - 1, 2), patchseg::Error);
}

TEST_CASE("compute_mesh_inputs is the builder's descriptors and every vertex's grid", "[pipeline][mesh_inputs]") {
  MannequinOptions m;
  m.cell_size = 0.12;
  const Mannequin figure = make_mannequin(m);
  MeshInputOptions options;
  options.grids.grid.resolution = 8;
  const MeshInputs inputs = compute_mesh_inputs(figure.mesh, options);
  const MeshInputBuilder builder(figure.mesh, options);
  CHECK(inputs.descriptors.channel_names == builder.descriptors().channel_names);
  CHECK(inputs.descriptors.values == builder.descriptors().values);
  const GridMaps all = builder.grids(0, figure.mesh.num_vertices());
  CHECK(inputs.grids.num_grids == figure.mesh.num_vertices());
  CHECK(inputs.grids.cell_vertices == all.cell_vertices);
  CHECK(inputs.grids.cell_weights == all.cell_weights);
  CHECK(inputs.report.records.size() == static_cast<std::size_t>(figure.mesh.num_vertices()));
  // Cell vertices (3 x int32) and weights (3 x float) of 8 x 8 cells.
  CHECK(builder.grid_bytes() == 8 * 8 * 3 * (4 + 4));
}
