#pragma once
// The discrete Laplace-Beltrami operator as a generalized problem L phi = lambda M phi:
// the cotangent stiffness matrix L and a diagonal mass matrix M.

#include <Eigen/SparseCore>

#include "host/geometry/triangle_corner_geometry.hpp"

namespace patchseg {

enum class MassMatrix {
  kMixedVoronoi,       // Meyer et al.'s mixed Voronoi area per vertex (default)
  kLumpedBarycentric,  // one third of each incident face's area
};

struct LaplaceBeltramiOptions {
  MassMatrix mass = MassMatrix::kMixedVoronoi;
  CornerGeometryOptions corners;
  // Vertices whose mass would be 0 (isolated, or only degenerate faces) get
  // this fraction of the mean positive vertex mass, so that M is positive
  // definite; they have no stiffness and are reported in `unsupported`.
  double mass_floor_ratio = 1e-8;

  bool operator==(const LaplaceBeltramiOptions&) const = default;
};

struct LaplaceBeltrami {
  // #V by #V symmetric positive semi-definite cotangent stiffness:
  // L(i,j) = -(cot a_ij + cot b_ij) / 2 for an edge, L(i,i) = -sum_j L(i,j).
  // Dimensionless (invariant to scaling the mesh).
  Eigen::SparseMatrix<double> stiffness;
  // Diagonal of M, squared mesh units; positive everywhere.
  VertexData<double> mass;
  // 1 for a vertex with no non-degenerate incident face (its mass is the floor).
  VertexData<unsigned char> unsupported;
  int num_degenerate_faces = 0;
};

// Builds the operator of `mesh` from its corner geometry, which must be
// compute_corner_geometry(mesh, options.corners). The stiffness is
// cotangent_laplacian() with weights cot / 2 and the degenerate faces left out.
// A step that needs the operator of a mesh another step also uses takes it
// from SurfaceGeometry (surface_geometry.hpp), which builds it once.
LaplaceBeltrami laplace_beltrami(const TriangleMesh& mesh, const TriangleCornerGeometry& corners,
                                 const LaplaceBeltramiOptions& options = {});
// The one-call form: computes the corner geometry, then the operator.
LaplaceBeltrami laplace_beltrami(const TriangleMesh& mesh, const LaplaceBeltramiOptions& options = {});

}  // namespace patchseg
