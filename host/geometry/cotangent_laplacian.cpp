#include "host/geometry/cotangent_laplacian.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace patchseg {

FaceEdgeLengths face_edge_lengths(const TriangleMesh& mesh) {
  FaceEdgeLengths lengths(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      lengths(f, k) = (mesh.vertex(mesh.faces(f, (k + 1) % 3)) - mesh.vertex(mesh.faces(f, k))).norm();
  return lengths;
}

double half_cotangent(const Eigen::Vector3d& l, int corner) {
  // The angle at corner k lies between edges k (to k+1) and k+2 (from k+2);
  // the opposite edge is k+1.
  const double a = l((corner + 1) % 3);  // opposite
  const double b = l(corner);
  const double c = l((corner + 2) % 3);
  // Kahan's stable Heron formula: sort x >= y >= z.
  double x = l(0), y = l(1), z = l(2);
  if (x < y) std::swap(x, y);
  if (y < z) std::swap(y, z);
  if (x < y) std::swap(x, y);
  const double p = (x + (y + z)) * (z - (x - y)) * (z + (x - y)) * (x + (y - z));
  if (!(p > 0.0)) return 0.0;
  const double area = 0.25 * std::sqrt(p);
  return (b * b + c * c - a * a) / (8.0 * area);
}

Eigen::SparseMatrix<double> cotangent_laplacian(int num_vertices, const Triangles& faces,
                                                const FaceData<Eigen::Vector3d>& half_cotangents,
                                                const FaceData<unsigned char>& skip) {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(faces.rows()) * 12);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    if (!skip.empty() && skip[f]) continue;
    for (int k = 0; k < 3; ++k) {
      // The edge opposite corner k joins corners k+1 and k+2.
      const double w = half_cotangents[f][k];
      const int i = faces(f, (k + 1) % 3);
      const int j = faces(f, (k + 2) % 3);
      triplets.emplace_back(i, j, -w);
      triplets.emplace_back(j, i, -w);
      triplets.emplace_back(i, i, w);
      triplets.emplace_back(j, j, w);
    }
  }
  Eigen::SparseMatrix<double> laplacian(num_vertices, num_vertices);
  laplacian.setFromTriplets(triplets.begin(), triplets.end());
  return laplacian;
}

Eigen::SparseMatrix<double> cotangent_laplacian(int num_vertices, const Triangles& faces,
                                                const FaceEdgeLengths& lengths) {
  FaceData<Eigen::Vector3d> weights(static_cast<std::size_t>(faces.rows()));
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d l = lengths.row(f).transpose();
    for (int k = 0; k < 3; ++k) weights[f][k] = half_cotangent(l, k);
  }
  return cotangent_laplacian(num_vertices, faces, weights);
}

}  // namespace patchseg
