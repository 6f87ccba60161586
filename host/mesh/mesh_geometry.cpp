#include "host/mesh/mesh_geometry.hpp"

#include <limits>

namespace patchseg {
namespace {

Eigen::Vector3d doubled_area_vector(const TriangleMesh& mesh, int f) {
  const Eigen::Vector3d a = mesh.vertex(mesh.faces(f, 0));
  const Eigen::Vector3d b = mesh.vertex(mesh.faces(f, 1));
  const Eigen::Vector3d c = mesh.vertex(mesh.faces(f, 2));
  return (b - a).cross(c - a);
}

}  // namespace

VertexData<Eigen::Vector3d> vertex_normals(const TriangleMesh& mesh) {
  VertexData<Eigen::Vector3d> normals(mesh.num_vertices(), Eigen::Vector3d::Zero());
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) normals[mesh.faces(f, k)] += doubled_area_vector(mesh, f);
  for (Eigen::Vector3d& n : normals)
    if (n.norm() > 0.0) n.normalize();
  return normals;
}

FaceData<double> face_areas(const TriangleMesh& mesh) {
  FaceData<double> areas(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) areas[f] = 0.5 * doubled_area_vector(mesh, f).norm();
  return areas;
}

double total_area(const TriangleMesh& mesh) {
  double sum = 0.0;
  for (double a : face_areas(mesh)) sum += a;
  return sum;
}

FaceData<Eigen::Vector3d> face_normals(const TriangleMesh& mesh) {
  FaceData<Eigen::Vector3d> normals(mesh.num_faces(), Eigen::Vector3d::Zero());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d n = doubled_area_vector(mesh, f);
    const double length = n.norm();
    if (length > 0.0) normals[f] = n / length;
  }
  return normals;
}

double signed_volume(const TriangleMesh& mesh, const std::vector<int>& faces) {
  if (faces.empty()) return 0.0;
  // Relative to the mean corner, so the sum does not lose precision far from
  // the origin and an open surface is measured against a point of its own.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (const int f : faces)
    for (int k = 0; k < 3; ++k) center += mesh.vertex(mesh.faces(f, k));
  center /= 3.0 * static_cast<double>(faces.size());
  double volume = 0.0;
  for (const int f : faces) {
    const Eigen::Vector3d a = mesh.vertex(mesh.faces(f, 0)) - center;
    const Eigen::Vector3d b = mesh.vertex(mesh.faces(f, 1)) - center;
    const Eigen::Vector3d c = mesh.vertex(mesh.faces(f, 2)) - center;
    volume += a.dot(b.cross(c));
  }
  return volume / 6.0;
}

double signed_volume(const TriangleMesh& mesh) {
  std::vector<int> faces(static_cast<std::size_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) faces[f] = f;
  return signed_volume(mesh, faces);
}

Eigen::Vector3d UnitFrame::to_unit(const Eigen::Vector3d& p) const {
  // Halved before the difference, which then cannot overflow.
  const Eigen::Vector3d q = (p / 2 - centre / 2) / half_diagonal;
  return q.cwiseMax(-1e150).cwiseMin(1e150);
}

UnitFrame unit_frame(const Positions& positions, const std::vector<int>& vertices) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const int v : vertices) {
    lo = lo.cwiseMin(positions.row(v).transpose());
    hi = hi.cwiseMax(positions.row(v).transpose());
  }
  UnitFrame frame;
  if (vertices.empty()) {
    frame.half_diagonal = 0;
    return frame;
  }
  const Eigen::Vector3d half_extent = hi / 2 - lo / 2;
  frame.centre = lo / 2 + hi / 2;
  frame.half_diagonal = half_extent.stableNorm();
  return frame;
}

}  // namespace patchseg
