#include "pipeline/mesh_inputs.hpp"

#include <catch2/catch.hpp>

#include "host/core/build_counts.hpp"
#include "host/mesh/mannequin.hpp"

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
  return {build_count(BuildKind::kTopology) - before.topology,
          build_count(BuildKind::kCornerGeometry) - before.corners,
          build_count(BuildKind::kLaplaceBeltrami) - before.laplace_beltrami};
}

}  // namespace

// The descriptors (spectrum, curvatures, AGD), the flow field and the grid
// maps of one mesh share one topology, one corner geometry and one
// Laplace-Beltrami operator (a step that built its own, or a geodesic solver
// per thread that built its own topology, would show here as a count above 1).
TEST_CASE("a mesh's inputs build its topology, corner geometry and operator once",
          "[pipeline][geometry]") {
  const Mannequin figure = make_mannequin({.seed = 3, .cell_size = 0.07});
  MeshInputOptions options;
  SECTION("the default feature set, WCA") {}
  SECTION("every descriptor kind, SWCA") { options.descriptors.feature_set = "SWCA"; }
  SECTION("no AGD channel: the flow field computes the AGD") {
    options.descriptors.feature_set = "WC";
  }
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
