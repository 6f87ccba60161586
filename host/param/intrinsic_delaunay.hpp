#pragma once
// Intrinsic Delaunay triangulation by edge flips (Bobenko and Springborn
// 2007; Fisher et al. 2007): the same vertices and the same surface metric,
// re-triangulated until every interior edge is Delaunay (opposite angles
// summing to at most pi), so every interior cotangent weight is >= 0.

#include "host/geometry/cotangent_laplacian.hpp"

namespace patchseg {

struct IntrinsicTriangulation {
  // #F by 3 vertex indices (the input's vertices), oriented as the input.
  Triangles faces;
  // #F by 3 intrinsic edge lengths, same convention as FaceEdgeLengths.
  FaceEdgeLengths lengths;
  int flips = 0;  // edge flips performed
};

struct IntrinsicDelaunayOptions {
  // An interior edge is flipped while cot(alpha) + cot(beta) < -tolerance;
  // the tolerance keeps co-circular configurations from flipping forever.
  double tolerance = 1e-12;
  // Safety bound on the number of flips, as a multiple of the face count.
  int max_flips_per_face = 100;
};

// Flips the triangulation of `mesh` (which must be manifold and consistently
// oriented, as a disk patch is) to an intrinsic Delaunay one. Edges on the
// boundary are never flipped. Throws patchseg::Error on a non-manifold edge.
IntrinsicTriangulation intrinsic_delaunay(const TriangleMesh& mesh, const IntrinsicDelaunayOptions& options = {});

}  // namespace patchseg
