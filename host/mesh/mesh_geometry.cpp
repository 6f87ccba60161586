#include "host/mesh/mesh_geometry.hpp"

namespace patchseg {
namespace {

Eigen::Vector3d doubled_area_vector(const TriangleMesh& mesh, int f) {
  const Eigen::Vector3d a = mesh.vertex(mesh.faces(f, 0));
  const Eigen::Vector3d b = mesh.vertex(mesh.faces(f, 1));
  const Eigen::Vector3d c = mesh.vertex(mesh.faces(f, 2));
  return (b - a).cross(c - a);
}

}  // namespace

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

double signed_volume(const TriangleMesh& mesh) {
  if (mesh.num_faces() == 0) return 0.0;
  // Relative to the mean corner, so the sum does not lose precision far from
  // the origin and an open surface is measured against a point of its own.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) center += mesh.vertex(mesh.faces(f, k));
  center /= 3.0 * mesh.num_faces();
  double volume = 0.0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.vertex(mesh.faces(f, 0)) - center;
    const Eigen::Vector3d b = mesh.vertex(mesh.faces(f, 1)) - center;
    const Eigen::Vector3d c = mesh.vertex(mesh.faces(f, 2)) - center;
    volume += a.dot(b.cross(c));
  }
  return volume / 6.0;
}

}  // namespace patchseg
