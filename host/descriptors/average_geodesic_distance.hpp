#pragma once
// Average geodesic distance (Hilaga et al., "Topology matching for fully
// automatic similarity estimation of 3D shapes", 2001): the area-weighted mean
// exact geodesic distance from a vertex to its connected component,
//   AGD(v) = (1 / A_c) integral_{S_c} d(v, p) dA(p).
// Exact all-pairs is quadratic; the integral is approximated by a quadrature
// over K well-spread source vertices s_k (farthest-point sampling):
//   AGD(v) ~ sum_k w_k d(v, s_k) / sum_k w_k,
// where w_k is the area (sum of vertex masses) of the geodesic Voronoi cell of
// s_k and d(v, s_k) = d(s_k, v) comes from one exact ICH run per source.

#include "host/geometry/surface_geometry.hpp"

namespace patchseg {

struct AgdOptions {
  // Number of quadrature sources K (at least one per connected component is
  // always taken); 0, or K >= #V, makes every vertex a source with its own mass
  // as weight, which is the exact discrete value. 32 keeps the mean relative
  // error under 1 % (0.57 % on the first human_seg training mesh; 0.48 % with 64,
  // 0.23 % with 128, 1.7 % with 16) at one ICH run per source.
  int num_sources = 32;
  // The vertex masses used as area weights (the mixed Voronoi areas by default).
  LaplaceBeltramiOptions mass_options;
};

struct AverageGeodesicDistance {
  // Per vertex, mesh units; 0 where the vertex belongs to no face.
  VertexData<double> distance;
  // The quadrature sources, in the order farthest-point sampling chose them,
  // and the area of each source's Voronoi cell (squared mesh units).
  std::vector<int> sources;
  std::vector<double> cell_area;
};

// Sources are chosen by farthest-point sampling on the edge graph (Dijkstra):
// first the vertex nearest to each component's area centroid, then repeatedly
// the vertex farthest from all chosen ones (ties to the lower index). The
// exact geodesics of the sources run in parallel (OpenMP; the result does not
// depend on the thread count).
// The AGD of geometry.mesh(), from its shared topology and operator
// (geometry.laplace_beltrami(options.mass_options)).
AverageGeodesicDistance average_geodesic_distance(const SurfaceGeometry& geometry, const AgdOptions& options = {});
// The one-call form, for a mesh whose geometry no other step shares.
AverageGeodesicDistance average_geodesic_distance(const TriangleMesh& mesh, const AgdOptions& options = {});

}  // namespace patchseg
