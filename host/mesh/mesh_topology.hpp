#pragma once
// Connectivity of a triangle mesh: edges in MeshCNN order, edge-face and
// vertex adjacency, boundary loops and connected components.

#include <vector>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

// Compressed rows: the entries of row i are values[offsets[i] .. offsets[i+1]).
struct AdjacencyList {
  std::vector<int> offsets;
  std::vector<int> values;

  int row_size(int i) const { return offsets[i + 1] - offsets[i]; }
  const int* row_begin(int i) const { return values.data() + offsets[i]; }
  const int* row_end(int i) const { return values.data() + offsets[i + 1]; }
};

struct MeshTopology {
  // #E by 2 vertex indices (smaller first). Edge order is MeshCNN's: walk the
  // faces in order, visit (a,b), (b,c), (c,a), number each undirected edge the
  // first time it is seen.
  Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor> edges;
  // #F by 3: face_edges(f, k) is the edge from corner k to corner (k+1) % 3.
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> face_edges;
  // Per edge, the faces that contain it (two on a manifold interior edge, one
  // on a boundary edge, more on a non-manifold edge).
  AdjacencyList edge_faces;
  // Per vertex, incident faces in increasing index.
  AdjacencyList vertex_faces;
  // Per vertex, neighbouring vertices in increasing index.
  AdjacencyList vertex_neighbors;
  // Per face, component index; per vertex too (-1 for isolated vertices).
  FaceData<int> face_component;
  VertexData<int> vertex_component;
  int num_components = 0;
  // Boundary loops as vertex cycles following the boundary edges' face order.
  std::vector<std::vector<int>> boundary_loops;

  int num_edges() const { return static_cast<int>(edges.rows()); }
  bool is_boundary_edge(int e) const { return edge_faces.row_size(e) == 1; }
};

// Builds the connectivity of `mesh`. Works on any triangle soup with valid
// indices, manifold or not; boundary loops are traced only through manifold
// boundary vertices.
MeshTopology build_topology(const TriangleMesh& mesh);

}  // namespace patchseg
