#pragma once
// Loop subdivision: each triangle becomes four; new vertices sit on edges.

#include "host/mesh/mesh_topology.hpp"

namespace patchseg {

struct LoopSubdivision {
  TriangleMesh mesh;
  // For each new face, the face of the input it lies in (for label transfer).
  FaceData<int> parent_face;
  // For each new vertex: the input vertex it came from, or -1 for an edge vertex.
  VertexData<int> parent_vertex;
  // For each new vertex made on an edge: that input edge, else -1.
  VertexData<int> parent_edge;
};

// One step of Loop's scheme (Warren's weights for interior vertices, the
// cubic B-spline rule on boundaries). Vertices 0..#V-1 keep their indices; edge
// vertex of edge e gets index #V + e.
LoopSubdivision loop_subdivide(const TriangleMesh& mesh);

}  // namespace patchseg
