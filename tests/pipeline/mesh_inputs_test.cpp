// A mesh's inputs to the network (pipeline/mesh_inputs.hpp): the per-mesh
// geometry is built once per option set, the grid maps of vertex ranges are
// those of the whole mesh, and the one-call form equals the builder's parts.

#include "pipeline/mesh_inputs.hpp"

#include <algorithm>
#include <catch2/catch.hpp>

#include "host/core/build_counts.hpp"
#include "host/core/error.hpp"
#include "host/descriptors/position_smoothing.hpp"
#include "host/mesh/mannequin.hpp"
#include "host/mesh/mesh_topology.hpp"

using namespace patchseg;
using namespace patchseg::pipeline;

namespace {

// Builds of the per-mesh geometry made while `run` runs (the counters are
// process-wide and count every call of the builders, on any thread).
struct Builds {
  std::int64_t topology = 0;
  std::int64_t corners = 0;
  std::int64_t laplace_beltrami = 0;
};

template <typename Run>
Builds count_builds(Run&& run) {
  const Builds before{build_count(BuildKind::kTopology), build_count(BuildKind::kCornerGeometry),
                      build_count(BuildKind::kLaplaceBeltrami)};
  run();
  return {build_count(BuildKind::kTopology) - before.topology, build_count(BuildKind::kCornerGeometry) - before.corners,
          build_count(BuildKind::kLaplaceBeltrami) - before.laplace_beltrami};
}

}  // namespace

// The descriptors (spectrum, curvatures, AGD), the flow field and the grid
// maps of one mesh share one topology, one corner geometry and one
// Laplace-Beltrami operator (a step that built its own, or a geodesic solver
// per thread that built its own topology, would show here as a count above 1).
TEST_CASE("a mesh's inputs build its topology, corner geometry and operator once", "[pipeline][geometry]") {
  const Mannequin figure = make_mannequin({.seed = 3, .cell_size = 0.07});
  MeshInputOptions options;
  SECTION("the default feature set, WCA") {}
  SECTION("every descriptor kind, SWCA") { options.descriptors.feature_set = "SWCA"; }
  SECTION("no AGD channel: the flow field computes the AGD") { options.descriptors.feature_set = "WC"; }
  SECTION("smoothed curvatures, which solve with the operator") {
    options.descriptors.curvature.smoothing_length = 0.05;
  }
  MeshInputs inputs;
  const Builds builds = count_builds([&] { inputs = compute_mesh_inputs(figure.mesh, options); });
  CHECK(inputs.grids.num_grids == figure.mesh.num_vertices());
  CHECK(builds.topology == 1);
  CHECK(builds.corners == 1);
  CHECK(builds.laplace_beltrami == 1);
}

TEST_CASE("a mesh's inputs build the geometry once per distinct option set", "[pipeline][geometry]") {
  const Mannequin figure = make_mannequin({.seed = 3, .cell_size = 0.07});
  MeshInputOptions options;
  // The curvatures' corners differ from the operator's: two corner
  // geometries; the AGD's masses differ: a second operator on shared corners.
  options.descriptors.curvature.corners.degenerate_shape_ratio = 1e-5;
  options.descriptors.agd.mass_options.mass = MassMatrix::kLumpedBarycentric;
  const Builds builds = count_builds([&] { compute_mesh_inputs(figure.mesh, options); });
  CHECK(builds.topology == 1);
  CHECK(builds.corners == 2);
  CHECK(builds.laplace_beltrami == 2);
}

TEST_CASE("MeshInputBuilder builds no geometry again per vertex range", "[pipeline][geometry]") {
  const Mannequin figure = make_mannequin({.seed = 3, .cell_size = 0.07});
  const int n = figure.mesh.num_vertices();
  const Builds builds = count_builds([&] {
    const MeshInputBuilder builder(figure.mesh, MeshInputOptions{});
    builder.grids(0, n / 2);
    builder.grids(n / 2, n - n / 2);
  });
  CHECK(builds.topology == 1);
  CHECK(builds.corners == 1);
  CHECK(builds.laplace_beltrami == 1);
}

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

TEST_CASE("Taubin steps make the inputs of the smoothed mesh", "[pipeline][mesh_inputs]") {
  MannequinOptions m;
  m.cell_size = 0.12;
  const Mannequin figure = make_mannequin(m);
  MeshInputOptions options;
  options.grids.grid.resolution = 8;
  options.taubin_steps = 3;
  TriangleMesh smoothed = figure.mesh;
  TaubinOptions taubin;
  taubin.steps = 3;
  smoothed.vertices = taubin_smoothed_positions(figure.mesh, build_topology(figure.mesh), taubin);
  REQUIRE(smoothed.vertices != figure.mesh.vertices);
  const MeshInputs inputs = compute_mesh_inputs(figure.mesh, options);
  options.taubin_steps = 0;
  const MeshInputs expected = compute_mesh_inputs(smoothed, options);
  CHECK(inputs.descriptors.values == expected.descriptors.values);
  CHECK(inputs.grids.cell_vertices == expected.grids.cell_vertices);
  CHECK(inputs.grids.cell_weights == expected.grids.cell_weights);
  CHECK(compute_mesh_inputs(figure.mesh, options).descriptors.values != inputs.descriptors.values);
}
