#include <catch2/catch.hpp>

#include "host/geometry/surface_geometry.hpp"
#include "host/grid_maps/flow_field.hpp"
#include "tests/host/patch/patch_test_support.hpp"

using namespace patchseg;
using test::kGeometryTolerance;

TEST_CASE("sources and sinks of x on a plane are its left and right sides and u = x / width", "[param]") {
  const double width = 2.0;
  const TriangleMesh mesh = make_plane_grid(8, 6, width, 1.0, 0.3, 8);
  const SurfaceGeometry geometry(mesh);
  VertexData<double> x(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) x[v] = mesh.vertex(v).x();
  const FlowField flow = compute_flow_field(geometry, x);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double px = mesh.vertex(v).x();
    CHECK((flow.role[v] == FlowRole::kSource) == (px == 0.0));
    CHECK((flow.role[v] == FlowRole::kSink) == (px == width));
    // The cotangent Laplacian reproduces linear functions, with the natural
    // (zero-flux) condition on the top and bottom sides.
    CHECK(flow.potential[v] == Approx(px / width).margin(kGeometryTolerance));
  }
  for (int f = 0; f < mesh.num_faces(); ++f)
    CHECK((flow.gradient[f] - Eigen::Vector3d(1.0 / width, 0.0, 0.0)).norm() < kGeometryTolerance);
}

TEST_CASE("sinks are local maxima above the level, per component", "[param]") {
  // Two copies of a grid side by side; s = distance to each copy's own centre:
  // one source (the centre) and the four corners as sinks in each.
  TriangleMesh one = make_plane_grid(6, 6, 1.0, 1.0);
  TriangleMesh two;
  two.vertices.resize(2 * one.num_vertices(), 3);
  two.faces.resize(2 * one.num_faces(), 3);
  two.vertices.topRows(one.num_vertices()) = one.vertices;
  two.vertices.bottomRows(one.num_vertices()) = one.vertices;
  two.vertices.bottomRows(one.num_vertices()).col(0).array() += 3.0;
  two.faces.topRows(one.num_faces()) = one.faces;
  two.faces.bottomRows(one.num_faces()) = one.faces.array() + one.num_vertices();
  const MeshTopology topology = build_topology(two);
  REQUIRE(topology.num_components == 2);
  VertexData<double> s(two.num_vertices());
  for (int v = 0; v < two.num_vertices(); ++v) {
    const Eigen::Vector3d c(v < one.num_vertices() ? 0.5 : 3.5, 0.5, 0.0);
    // Scaled differently per component: the rule normalises per component.
    s[v] = (v < one.num_vertices() ? 1.0 : 10.0) * (two.vertex(v) - c).norm();
  }
  const VertexData<FlowRole> role = flow_sources_and_sinks(two, topology, s);
  int sources = 0, sinks = 0;
  for (int v = 0; v < two.num_vertices(); ++v) {
    sources += role[v] == FlowRole::kSource;
    sinks += role[v] == FlowRole::kSink;
    const Eigen::Vector3d p = one.vertex(v % one.num_vertices());
    const bool corner = (p.x() == 0.0 || p.x() == 1.0) && (p.y() == 0.0 || p.y() == 1.0);
    CHECK((role[v] == FlowRole::kSink) == corner);
  }
  CHECK(sources == 2);
  CHECK(sinks == 8);
  const FlowField flow = solve_flow_field(two, topology, laplace_beltrami(two).stiffness, role);
  for (int v = 0; v < two.num_vertices(); ++v) {
    CHECK(flow.potential[v] >= -kGeometryTolerance);
    CHECK(flow.potential[v] <= 1.0 + kGeometryTolerance);
  }
}

TEST_CASE("a constant scalar gives sources only and a zero field", "[param]") {
  const TriangleMesh mesh = make_plane_grid(3, 3, 1.0, 1.0);
  const SurfaceGeometry geometry(mesh);
  const FlowField flow = compute_flow_field(geometry, VertexData<double>(mesh.num_vertices(), 2.0));
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    CHECK(flow.role[v] == FlowRole::kSource);
    CHECK(flow.potential[v] == 0.0);
  }
  for (int f = 0; f < mesh.num_faces(); ++f) CHECK(flow.gradient[f].norm() == 0.0);
}
