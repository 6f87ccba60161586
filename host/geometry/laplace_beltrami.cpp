#include "host/geometry/laplace_beltrami.hpp"

#include "host/core/build_counts.hpp"
#include "host/core/error.hpp"
#include "host/geometry/cotangent_laplacian.hpp"

namespace patchseg {

LaplaceBeltrami laplace_beltrami(const TriangleMesh& mesh, const TriangleCornerGeometry& geometry,
                                 const LaplaceBeltramiOptions& options) {
  record_build(BuildKind::kLaplaceBeltrami);
  const int nv = mesh.num_vertices();
  if (static_cast<int>(geometry.cotangent.size()) != mesh.num_faces())
    throw Error("the Laplace-Beltrami operator got corner geometry of " + std::to_string(geometry.cotangent.size()) +
                " faces for a mesh of " + std::to_string(mesh.num_faces()));

  FaceData<Eigen::Vector3d> half_cotangents(geometry.cotangent.size());
  for (std::size_t f = 0; f < geometry.cotangent.size(); ++f) half_cotangents[f] = 0.5 * geometry.cotangent[f];
  LaplaceBeltrami lb;
  lb.stiffness = cotangent_laplacian(nv, mesh.faces, half_cotangents, geometry.degenerate);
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

LaplaceBeltrami laplace_beltrami(const TriangleMesh& mesh, const LaplaceBeltramiOptions& options) {
  return laplace_beltrami(mesh, compute_corner_geometry(mesh, options.corners), options);
}

}  // namespace patchseg
