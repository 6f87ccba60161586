#include "host/geometry/surface_geometry.hpp"

#include <catch2/catch.hpp>

#include "host/core/build_counts.hpp"
#include "host/mesh/mesh_primitives.hpp"

using namespace patchseg;

TEST_CASE("SurfaceGeometry builds each part once per option set", "[geometry]") {
  const TriangleMesh mesh = make_icosphere(1.0, 2);
  const SurfaceGeometry geometry(mesh);
  const std::int64_t topology0 = build_count(BuildKind::kTopology);
  const std::int64_t corners0 = build_count(BuildKind::kCornerGeometry);
  const std::int64_t lb0 = build_count(BuildKind::kLaplaceBeltrami);

  const MeshTopology& topology = geometry.topology();
  CHECK(&geometry.topology() == &topology);
  CHECK(topology.num_edges() == 3 * mesh.num_faces() / 2);

  const LaplaceBeltrami& lb = geometry.laplace_beltrami();
  CHECK(&geometry.laplace_beltrami() == &lb);
  CHECK(&geometry.laplace_beltrami(LaplaceBeltramiOptions{}) == &lb);
  CHECK(&geometry.corners() == &geometry.corners(CornerGeometryOptions{}));

  LaplaceBeltramiOptions lumped;
  lumped.mass = MassMatrix::kLumpedBarycentric;
  const LaplaceBeltrami& other = geometry.laplace_beltrami(lumped);
  CHECK(&other != &lb);
  CHECK(&geometry.laplace_beltrami(lumped) == &other);
  CornerGeometryOptions strict;
  strict.degenerate_shape_ratio = 1e-3;
  CHECK(&geometry.corners(strict) != &geometry.corners());

  CHECK(build_count(BuildKind::kTopology) - topology0 == 1);
  CHECK(build_count(BuildKind::kCornerGeometry) - corners0 == 2);  // default and strict
  CHECK(build_count(BuildKind::kLaplaceBeltrami) - lb0 == 2);      // mixed and lumped masses

  // The shared parts are those of the one-call builders.
  const LaplaceBeltrami direct = laplace_beltrami(mesh);
  CHECK((Eigen::MatrixXd(direct.stiffness) - Eigen::MatrixXd(lb.stiffness)).norm() == 0.0);
  CHECK(direct.mass == lb.mass);
  CHECK(build_topology(mesh).edges == topology.edges);
}
