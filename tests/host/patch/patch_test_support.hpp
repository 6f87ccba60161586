#pragma once
// Tolerances and synthetic patches shared by the patch, param and raster
// tests: planar meshes whose geodesics are straight lines, so distances and
// directions at the source are known exactly without a geodesic solver.

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "host/geodesic/ich_geodesic.hpp"
#include "host/mesh/mesh_primitives.hpp"
#include "host/mesh/mesh_topology.hpp"
#include "host/patch/local_patch.hpp"

namespace patchseg::test {

// Tolerances, defined once.
// Round-off of double-precision geometry and sparse solves on small meshes.
constexpr double kGeometryTolerance = 1e-9;
// Single-precision barycentric weights and rasterized values.
constexpr double kFloatTolerance = 1e-5;

// A planar disk of `radius` in z = 0 centred on vertex 0 at the origin:
// `rings` rings of `sectors` vertices at equal angles (ring k at radius
// k * radius / rings, rotated by half a sector on odd rings), triangulated
// counter-clockwise seen from +z. The boundary ring is a regular polygon.
inline TriangleMesh make_disk_mesh(int rings, int sectors, double radius) {
  std::vector<Eigen::Vector3d> points{Eigen::Vector3d::Zero()};
  for (int k = 1; k <= rings; ++k)
    for (int j = 0; j < sectors; ++j) {
      const double t = 2.0 * std::numbers::pi * (j + 0.5 * (k % 2)) / sectors;
      points.emplace_back(radius * k / rings * std::cos(t), radius * k / rings * std::sin(t), 0.0);
    }
  auto id = [&](int k, int j) { return k == 0 ? 0 : 1 + (k - 1) * sectors + ((j % sectors) + sectors) % sectors; };
  std::vector<Eigen::Vector3i> faces;
  for (int j = 0; j < sectors; ++j) faces.emplace_back(0, id(1, j), id(1, j + 1));
  for (int k = 1; k < rings; ++k)
    for (int j = 0; j < sectors; ++j) {
      // Quad between rings k and k + 1, split along a-c.
      const int a = id(k, j), b = id(k + 1, j), c = id(k + 1, j + 1), d = id(k, j + 1);
      faces.emplace_back(a, b, c);
      faces.emplace_back(a, c, d);
    }
  TriangleMesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) mesh.vertices.row(i) = points[i].transpose();
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) mesh.faces.row(f) = faces[f].transpose();
  return mesh;
}

// Applies p -> rotation * p + shift to every vertex.
inline TriangleMesh moved(TriangleMesh mesh, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& shift) {
  for (int v = 0; v < mesh.num_vertices(); ++v) mesh.vertices.row(v) = (rotation * mesh.vertex(v) + shift).transpose();
  return mesh;
}

// Exact geodesics of a convex planar mesh (normal `normal`, the side its
// faces are counter-clockwise from): straight-line distances, and directions
// at the source measured counter-clockwise from the first edge of the
// source's lowest-index face, as GeodesicResult documents.
inline GeodesicResult planar_geodesics(const TriangleMesh& mesh, const MeshTopology& topology, int source,
                                       const Eigen::Vector3d& normal) {
  GeodesicResult result;
  result.source = source;
  const int n = mesh.num_vertices();
  result.distance = VertexData<double>(n, 0.0);
  result.source_angle = VertexData<double>(n, std::nan(""));
  const Eigen::Vector3d s = mesh.vertex(source);
  const int first_face = *topology.vertex_faces.row_begin(source);
  int corner = 0;
  while (mesh.faces(first_face, corner) != source) ++corner;
  const Eigen::Vector3d e1 = (mesh.vertex(mesh.faces(first_face, (corner + 1) % 3)) - s).normalized();
  const Eigen::Vector3d e2 = normal.normalized().cross(e1);
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d d = mesh.vertex(v) - s;
    result.distance[v] = d.norm();
    if (v == source) continue;
    double a = std::atan2(d.dot(e2), d.dot(e1));
    if (a < 0) a += 2.0 * std::numbers::pi;
    result.source_angle[v] = a;
  }
  for (const int* f = topology.vertex_faces.row_begin(source); f != topology.vertex_faces.row_end(source); ++f) {
    int k = 0;
    while (mesh.faces(*f, k) != source) ++k;
    const Eigen::Vector3d a = mesh.vertex(mesh.faces(*f, (k + 1) % 3)) - s;
    const Eigen::Vector3d b = mesh.vertex(mesh.faces(*f, (k + 2) % 3)) - s;
    result.total_angle += std::atan2(a.cross(b).norm(), a.dot(b));
  }
  return result;
}

// The patch of `center` with radius `radius` on a convex planar mesh.
inline LocalPatch planar_patch(const TriangleMesh& mesh, const MeshTopology& topology, int center, double radius,
                               const Eigen::Vector3d& normal = Eigen::Vector3d::UnitZ()) {
  LocalPatch patch;
  std::vector<int> scratch(mesh.num_vertices(), -1);
  extract_patch(mesh, topology, planar_geodesics(mesh, topology, center, normal), radius, patch, scratch);
  return patch;
}

}  // namespace patchseg::test
