#pragma once
// Quadric-error edge-collapse simplification (OpenMesh's decimater), keeping
// track of where every vertex went, so that labels computed on the simplified
// surface can be carried back to every vertex of the original one.

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

struct MeshSimplification {
  TriangleMesh mesh;  // the simplified mesh: a subset of the original vertices
  // Per original vertex, the simplified vertex it was collapsed into (itself
  // when it survived). Collapses follow edges, so the representative lies on
  // the same sheet of surface, never across a gap (a hand beside a thigh).
  VertexData<int> representative;
};

// Collapses edges in order of least quadric error until at most
// `target_vertices` remain (or no collapse is legal: the topology is kept).
// Vertices in no face are kept as they are. Throws patchseg::Error when
// target_vertices < 4.
MeshSimplification simplify_mesh(const TriangleMesh& mesh, int target_vertices);

}  // namespace patchseg
