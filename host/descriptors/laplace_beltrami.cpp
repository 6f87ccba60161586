#include "host/descriptors/laplace_beltrami.hpp"

#include <vector>

namespace patchseg {

LaplaceBeltrami laplace_beltrami(const TriangleMesh& mesh, const LaplaceBeltramiOptions& options) {
  const int nv = mesh.num_vertices();
  const TriangleCornerGeometry geometry = compute_corner_geometry(mesh, options.corners);

  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(mesh.num_faces()) * 12);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (geometry.degenerate[f]) continue;
    for (int k = 0; k < 3; ++k) {
      // The edge opposite corner k joins corners k+1 and k+2.
      const int i = mesh.faces(f, (k + 1) % 3);
      const int j = mesh.faces(f, (k + 2) % 3);
      const double w = 0.5 * geometry.cotangent[f][k];
      triplets.emplace_back(i, j, -w);
      triplets.emplace_back(j, i, -w);
      triplets.emplace_back(i, i, w);
      triplets.emplace_back(j, j, w);
    }
  }
  LaplaceBeltrami lb;
  lb.stiffness.resize(nv, nv);
  lb.stiffness.setFromTriplets(triplets.begin(), triplets.end());
  lb.stiffness.makeCompressed();
  lb.num_degenerate_faces = geometry.num_degenerate;

  lb.mass = options.mass == MassMatrix::kMixedVoronoi ? vertex_mixed_areas(mesh, geometry)
                                                      : vertex_barycentric_areas(mesh, geometry);
  double sum = 0.0;
  int positive = 0;
  for (double m : lb.mass)
    if (m > 0.0) {
      sum += m;
      ++positive;
    }
  const double floor = positive > 0 ? options.mass_floor_ratio * sum / positive : 1.0;
  lb.unsupported = VertexData<unsigned char>(nv, 0);
  for (int v = 0; v < nv; ++v)
    if (!(lb.mass[v] > 0.0)) {
      lb.mass[v] = floor;
      lb.unsupported[v] = 1;
    }
  return lb;
}

}  // namespace patchseg
