#include <catch2/catch.hpp>

#include "host/geometry/surface_geometry.hpp"
#include "host/grid_maps/flow_alignment.hpp"
#include "host/param/harmonic_map.hpp"
#include "host/param/polar_map.hpp"
#include "host/patch/patch_topology.hpp"
#include "tests/host/patch/patch_test_support.hpp"

using namespace patchseg;
using test::kGeometryTolerance;

namespace {

// A rotation taking the plane z = 0 to a tilted plane.
Eigen::Matrix3d tilt() {
  return (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 0.5).normalized()) *
          Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

}  // namespace

TEST_CASE("alignment turns a planar patch's flow direction into +x (polar map)", "[param]") {
  const Eigen::Matrix3d rotation = tilt();
  const Eigen::Vector3d normal = rotation * Eigen::Vector3d::UnitZ();
  const TriangleMesh flat = make_plane_grid(10, 10, 1.0, 1.0, 0.3, 6);
  const TriangleMesh mesh = test::moved(flat, rotation, Eigen::Vector3d(0.3, -2.0, 1.0));
  const SurfaceGeometry geometry(mesh);
  const MeshTopology& topology = geometry.topology();
  const double radius = 0.3;
  const int center = 5 * 11 + 5;
  const LocalPatch patch = test::planar_patch(mesh, topology, center, radius, normal);
  // s = a grid coordinate, read on the flat copy so whole sides tie exactly:
  // the rule makes one side the sources, the opposite side the sinks, and u is linear.
  for (const Eigen::Vector3d& axis2d :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, -1, 0)}) {
    VertexData<double> s(mesh.num_vertices());
    for (int v = 0; v < mesh.num_vertices(); ++v) s[v] = flat.vertex(v).dot(axis2d);
    const FlowField flow = compute_flow_field(geometry, s);
    PlanarMap map;
    geodesic_polar_map(patch, map);
    const FlowAlignment alignment = align_to_flow(patch, flow, {}, map);
    CHECK(alignment.direction.source == FlowDirectionSource::kFlow);
    const Eigen::Vector3d x_axis = rotation * axis2d;
    const Eigen::Vector3d y_axis = normal.cross(x_axis);
    const Eigen::Vector3d c = mesh.vertex(center);
    for (int v = 0; v < patch.mesh.num_vertices(); ++v) {
      const Eigen::Vector3d d = patch.mesh.vertex(v) - c;
      CHECK((map.uv[v] - Eigen::Vector2d(d.dot(x_axis), d.dot(y_axis)) / radius).norm() < kGeometryTolerance);
    }
  }
}

TEST_CASE("alignment turns a planar disk's flow direction into +x (harmonic map)", "[param]") {
  const Eigen::Matrix3d rotation = tilt();
  const Eigen::Vector3d normal = rotation * Eigen::Vector3d::UnitZ();
  const double radius = 1.5;
  const TriangleMesh disk = test::moved(test::make_disk_mesh(4, 12, radius), rotation, Eigen::Vector3d(1, 2, 3));
  const MeshTopology topology = build_topology(disk);
  // u = 0 at the centre vertex and 1 at the boundary vertex 1 + 3 * 12 + 5:
  // its gradient at the centre is not along any axis of the mesh.
  VertexData<FlowRole> role(disk.num_vertices(), FlowRole::kFree);
  role[0] = FlowRole::kSource;
  const int sink = 1 + 3 * 12 + 5;
  role[sink] = FlowRole::kSink;
  const FlowField flow = solve_flow_field(disk, topology, laplace_beltrami(disk).stiffness, role);
  const LocalPatch patch = test::planar_patch(disk, topology, 0, 0.99 * radius, normal);
  const PatchTopology topo = analyze_patch_topology(patch.mesh);
  REQUIRE(topo.is_disk());
  PlanarMap map;
  REQUIRE(harmonic_map(patch.mesh, topo.loops[0], 0, {}, map));
  const FlowAlignment alignment = align_to_flow(patch, flow, {}, map);
  REQUIRE(alignment.direction.source == FlowDirectionSource::kFlow);
  // The expected +x: the area-weighted mean of the fan's face gradients
  // (all in one plane here, so the mean is an ordinary vector mean).
  const CenterFan fan = center_fan(patch);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const CenterFan::Wedge& w : fan.wedges) {
    const double area = 0.5 * (patch.mesh.vertex(w.first) - patch.mesh.vertex(0))
                                  .cross(patch.mesh.vertex(w.second) - patch.mesh.vertex(0))
                                  .norm();
    mean += area * flow.gradient[patch.mesh_face[w.face]];
  }
  const Eigen::Vector3d x_axis = mean.normalized();
  const Eigen::Vector3d y_axis = normal.cross(x_axis);
  // The harmonic map of a planar disk is the disk scaled, so after alignment
  // every vertex sits at its in-plane coordinates along the flow.
  const Eigen::Vector3d c = disk.vertex(0);
  for (int v = 0; v < patch.mesh.num_vertices(); ++v) {
    const Eigen::Vector3d d = patch.mesh.vertex(v) - c;
    CHECK((map.uv[v] - Eigen::Vector2d(d.dot(x_axis), d.dot(y_axis)) / radius).norm() < kGeometryTolerance);
  }
  // And the mapped flow direction is now +x.
  CHECK(std::abs(map_angle_of_direction(fan, patch, map, alignment.direction.tangent_angle)) < kGeometryTolerance);
}

TEST_CASE("where the flow vanishes the steepest edge, then the first edge, orients the patch", "[param]") {
  const TriangleMesh mesh = make_plane_grid(6, 6, 1.0, 1.0, 0.2, 3);
  const SurfaceGeometry geometry(mesh);
  const MeshTopology& topology = geometry.topology();
  const int center = 3 * 7 + 3;
  const LocalPatch patch = test::planar_patch(mesh, topology, center, 0.2);
  FlowField flow;
  flow.potential = VertexData<double>(mesh.num_vertices(), 0.0);
  flow.gradient = FaceData<Eigen::Vector3d>(mesh.num_faces(), Eigen::Vector3d::Zero());
  flow.role = VertexData<FlowRole>(mesh.num_vertices(), FlowRole::kFree);

  SECTION("constant u: the first fan edge becomes +x") {
    PlanarMap map;
    geodesic_polar_map(patch, map);
    const FlowAlignment alignment = align_to_flow(patch, flow, {}, map);
    CHECK(alignment.direction.source == FlowDirectionSource::kFirstEdge);
    const int first = center_fan(patch).wedges[0].first;
    CHECK(std::abs(map.uv[first].y()) < kGeometryTolerance);
    CHECK(map.uv[first].x() > 0.0);
  }
  SECTION("u rising only towards one neighbour: that edge becomes +x") {
    const CenterFan fan = center_fan(patch);
    const int neighbour = fan.wedges[3].first;
    flow.potential[patch.mesh_vertex[neighbour]] = 1.0;
    PlanarMap map;
    geodesic_polar_map(patch, map);
    const FlowAlignment alignment = align_to_flow(patch, flow, {}, map);
    CHECK(alignment.direction.source == FlowDirectionSource::kSteepestEdge);
    CHECK(std::abs(map.uv[neighbour].y()) < kGeometryTolerance);
    CHECK(map.uv[neighbour].x() > 0.0);
  }
  SECTION("u falling towards one neighbour: the opposite direction becomes +x") {
    const CenterFan fan = center_fan(patch);
    const int neighbour = fan.wedges[2].first;
    flow.potential[patch.mesh_vertex[neighbour]] = -1.0;
    PlanarMap map;
    geodesic_polar_map(patch, map);
    align_to_flow(patch, flow, {}, map);
    CHECK(std::abs(map.uv[neighbour].y()) < kGeometryTolerance);
    CHECK(map.uv[neighbour].x() < 0.0);
  }
}
