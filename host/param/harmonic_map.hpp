#pragma once
// Harmonic map of a disk patch onto the unit disk (paper section 3.2, eqs. 1
// and 2): boundary vertices on the unit circle by cumulative arc length,
// interior vertices solving the discrete Laplace equation, then a Mobius
// automorphism putting the centre vertex at the origin.

#include <string>
#include <vector>

#include "host/geometry/cotangent_laplacian.hpp"
#include "host/param/planar_map.hpp"

namespace patchseg {

enum class HarmonicWeights {
  // Cotangent weights of the patch's own triangles (the paper's c_ij); they
  // are negative across edges whose opposite angles sum past pi, and then the
  // map can fold.
  kCotangent,
  // Cotangent weights of the intrinsic Delaunay triangulation of the patch:
  // never negative on interior edges, so with the convex (circle) boundary
  // the map is one-to-one on that triangulation (Tutte's theorem); the map is
  // piecewise linear on the intrinsic triangles, which become map.faces.
  kIntrinsicDelaunay,
  // The paper's cotangent map where it is one-to-one, and the intrinsic
  // Delaunay map for the patches where it folds: the fold rate of the
  // second at about half the cost (measured in docs/METHOD.md).
  kCotangentThenIntrinsicDelaunay,
};

// "cotan", "intrinsic" or "auto" (kCotangentThenIntrinsicDelaunay), as the
// command line spells them; throws patchseg::Error on any other name.
HarmonicWeights parse_harmonic_weights(const std::string& name);

struct HarmonicMapOptions {
  // Default: cotangent, falling back to intrinsic Delaunay where it folds.
  HarmonicWeights weights = HarmonicWeights::kCotangentThenIntrinsicDelaunay;
};

// Solves the discrete Laplace equation sum_j w_ij (x_j - x_i) = 0 (eq. 1) at
// every vertex of `faces` that is not in `fixed`, with `values` given at the
// fixed vertices (Dirichlet condition); w_ij are the cotangent weights of the
// triangulation (faces, lengths). Writes the solution into `values` (#V
// entries; vertices in no face are left as they are) and returns false when
// the SimplicialLDLT solve fails.
bool harmonic_extension(int num_vertices, const Triangles& faces, const FaceEdgeLengths& lengths,
                        const std::vector<int>& fixed, VertexData<Eigen::Vector2d>& values);

// Maps `patch` (a topological disk) to the unit disk. `boundary` is its
// boundary loop with the patch on the left (PatchTopology::loops[0]); it is
// placed counter-clockwise on the circle starting at angle 0, so the map keeps
// the mesh's orientation. `center` (a patch vertex not on the boundary) is
// moved to the origin by a Mobius automorphism; pass -1 to skip that step.
// Fills `map` (kind kHarmonic, flipped_faces counted on map.faces) and returns
// true; returns false (map undefined) when the linear solve fails or the
// centre lies on the boundary.
bool harmonic_map(const TriangleMesh& patch, const std::vector<int>& boundary, int center,
                  const HarmonicMapOptions& options, PlanarMap& map);

}  // namespace patchseg
