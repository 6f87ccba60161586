#include "host/geometry/triangle_corner_geometry.hpp"

#include <algorithm>
#include <cmath>

#include "host/core/build_counts.hpp"

namespace patchseg {

TriangleCornerGeometry compute_corner_geometry(const TriangleMesh& mesh, const CornerGeometryOptions& options) {
  record_build(BuildKind::kCornerGeometry);
  const int nf = mesh.num_faces();
  TriangleCornerGeometry g;
  g.angle = FaceData<Eigen::Vector3d>(nf, Eigen::Vector3d::Zero());
  g.cotangent = FaceData<Eigen::Vector3d>(nf, Eigen::Vector3d::Zero());
  g.mixed_area = FaceData<Eigen::Vector3d>(nf, Eigen::Vector3d::Zero());
  g.area = FaceData<double>(nf, 0.0);
  g.degenerate = FaceData<unsigned char>(nf, 0);
  for (int f = 0; f < nf; ++f) {
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) p[k] = mesh.vertex(mesh.faces(f, k));
    // e[k] is the edge opposite corner k, from corner k+1 to corner k+2.
    Eigen::Vector3d e[3];
    double len2[3];
    for (int k = 0; k < 3; ++k) {
      e[k] = p[(k + 2) % 3] - p[(k + 1) % 3];
      len2[k] = e[k].squaredNorm();
    }
    const double double_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    g.area[f] = 0.5 * double_area;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = p[(k + 1) % 3] - p[k];
      const Eigen::Vector3d b = p[(k + 2) % 3] - p[k];
      g.angle[f][k] = std::atan2(a.cross(b).norm(), a.dot(b));
    }
    const double longest2 = std::max({len2[0], len2[1], len2[2]});
    const bool degenerate =
        !(longest2 > 0.0) || !std::isfinite(double_area) || double_area < options.degenerate_shape_ratio * longest2;
    if (degenerate) {
      g.degenerate[f] = 1;
      ++g.num_degenerate;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = p[(k + 1) % 3] - p[k];
      const Eigen::Vector3d b = p[(k + 2) % 3] - p[k];
      g.cotangent[f][k] = a.dot(b) / double_area;
    }
    int obtuse = -1;
    for (int k = 0; k < 3; ++k)
      if (g.cotangent[f][k] < 0.0) obtuse = k;
    for (int k = 0; k < 3; ++k) {
      double a;
      if (obtuse < 0) {
        // Voronoi region of corner k: (|e_{k+1}|^2 cot_{k+1} + |e_{k+2}|^2 cot_{k+2}) / 8,
        // where e_{j} is the edge opposite corner j (both adjacent to corner k).
        const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        a = (len2[k1] * g.cotangent[f][k1] + len2[k2] * g.cotangent[f][k2]) / 8.0;
      } else {
        a = (k == obtuse) ? g.area[f] / 2.0 : g.area[f] / 4.0;
      }
      g.mixed_area[f][k] = a;
    }
  }
  return g;
}

VertexData<double> vertex_mixed_areas(const TriangleMesh& mesh, const TriangleCornerGeometry& geometry) {
  VertexData<double> area(mesh.num_vertices(), 0.0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) area[mesh.faces(f, k)] += geometry.mixed_area[f][k];
  return area;
}

VertexData<double> vertex_barycentric_areas(const TriangleMesh& mesh, const TriangleCornerGeometry& geometry) {
  VertexData<double> area(mesh.num_vertices(), 0.0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (geometry.degenerate[f]) continue;
    for (int k = 0; k < 3; ++k) area[mesh.faces(f, k)] += geometry.area[f] / 3.0;
  }
  return area;
}

}  // namespace patchseg
