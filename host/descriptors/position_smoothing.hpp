#pragma once
// Taubin's lambda|mu smoothing of vertex positions ("A signal processing
// approach to fair surface design", 1995): each step moves every vertex by
// lambda toward the mean of its edge neighbours, then by mu (< -lambda) away
// from it, along its normal, which damps the vertex-scale ripples of measurement noise while it
// keeps the low frequencies, and so the size of the shape (plain Laplacian
// smoothing shrinks it). Used before the curvatures, which differentiate the
// positions twice and are the descriptors noise moves most (docs/METHOD.md,
// "Noise").

#include "host/mesh/mesh_topology.hpp"
#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

struct TaubinOptions {
  int steps = 0;        // lambda|mu pairs; 0 leaves the positions
  double lambda = 0.5;  // Taubin's values: pass-band k = 1/lambda + 1/mu = 0.11
  double mu = -0.53;
};

// mesh       #V by 3 positions, #F triangles
// topology   build_topology(mesh) (its vertex neighbours are read)
// Returns #V by 3 smoothed positions, in mesh units; vertices without
// neighbours keep theirs. Uniform (umbrella) weights: the mean of the
// neighbours; each move is projected on the current vertex normal, so the
// vertices do not drift along the surface (which would reshape the triangles
// and move the one-ring curvatures of a clean mesh too). Throws patchseg::Error for negative steps or lambda outside
// (0, 1], or mu not below -lambda.
Positions taubin_smoothed_positions(const TriangleMesh& mesh, const MeshTopology& topology,
                                    const TaubinOptions& options);

}  // namespace patchseg
