#pragma once
// Per-vertex curvatures by Meyer et al.'s discrete operators ("Discrete
// differential-geometry operators for triangulated 2-manifolds", 2003):
//   Gaussian  K = (2 pi - sum of corner angles) / A_mixed       (angle deficit)
//   mean      H = (K_vec . n) / 2, K_vec = (1 / (2 A_mixed)) sum_j (cot a_ij + cot b_ij)(x_i - x_j)
//   principal k_min, k_max = H -/+ sqrt(max(H^2 - K, 0))
// with n the area-weighted vertex normal. Sign convention: H > 0 on a convex
// surface whose faces are counter-clockwise seen from outside (a sphere of
// radius R has H = k_min = k_max = 1/R, K = 1/R^2).
//
// One-ring operators follow the triangulation: on a coarse mesh the same
// surface meshed twice gives quite different values. Optionally each of the
// four is then diffused over a fixed share of the surface (implicit heat
// flow, (M + t L) k_s = M k), which leaves constant curvature unchanged and
// makes the values depend on the surface rather than on its triangles.

#include "host/geometry/surface_geometry.hpp"

namespace patchseg {

struct CurvatureOptions {
  CornerGeometryOptions corners;
  // Diffusion length as a fraction of sqrt(total area): t = (l sqrt(A))^2 / 4,
  // so heat spreads about l sqrt(A) (a patch radius at m = 50 is 0.14). 0 keeps
  // the one-ring values.
  double smoothing_length = 0.0;
  // Taubin lambda|mu steps applied to the positions the four are computed on
  // (host/descriptors/position_smoothing.hpp): measurement noise, which the
  // operators differentiate twice, is damped before it reaches them, while
  // every other input keeps the positions as given. 0 uses the positions.
  int taubin_steps = 0;
};

struct VertexCurvatures {
  VertexData<double> minimal;   // k_min, 1 / mesh units
  VertexData<double> maximal;   // k_max, 1 / mesh units
  VertexData<double> mean;      // H, 1 / mesh units
  VertexData<double> gaussian;  // K, 1 / squared mesh units
  // 1 where the operators were not evaluated at the vertex itself: boundary
  // vertices (the angle deficit and the cotangent formula hold only inside) take
  // the mean of their interior neighbours' values (0 if none); vertices without
  // a non-degenerate incident face get 0.
  VertexData<unsigned char> extrapolated;
};

// The curvatures of geometry.mesh(), from its shared topology, corner
// geometry and (when smoothing) Laplace-Beltrami operator with options.corners.
VertexCurvatures vertex_curvatures(const SurfaceGeometry& geometry, const CurvatureOptions& options = {});
// The one-call form, for a mesh whose geometry no other step shares.
VertexCurvatures vertex_curvatures(const TriangleMesh& mesh, const CurvatureOptions& options = {});

}  // namespace patchseg
