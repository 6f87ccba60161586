#include "host/eval/face_neighbours.hpp"

namespace patchseg {

FaceNeighbours face_neighbours(const TriangleMesh& mesh) {
  const int nf = mesh.num_faces();
  const MeshTopology topology = build_topology(mesh);
  // Calls visit(g, length) for every other face g around each of f's edges.
  const auto for_each_neighbour = [&](int f, auto&& visit) {
    for (int k = 0; k < 3; ++k) {
      const int e = topology.face_edges(f, k);
      const double length = (mesh.vertex(topology.edges(e, 0)) - mesh.vertex(topology.edges(e, 1))).norm();
      for (const int* g = topology.edge_faces.row_begin(e); g != topology.edge_faces.row_end(e); ++g)
        if (*g != f) visit(*g, static_cast<float>(length));
    }
  };
  FaceNeighbours neighbours;
  AdjacencyList& faces = neighbours.faces;
  faces.offsets.assign(static_cast<std::size_t>(nf) + 1, 0);
  for (int f = 0; f < nf; ++f) {
    int count = 0;
    for_each_neighbour(f, [&](int, float) { ++count; });
    faces.offsets[static_cast<std::size_t>(f) + 1] = faces.offsets[static_cast<std::size_t>(f)] + count;
  }
  faces.values.resize(static_cast<std::size_t>(faces.offsets.back()));
  neighbours.edge_lengths.resize(faces.values.size());
  for (int f = 0; f < nf; ++f) {
    auto slot = static_cast<std::size_t>(faces.offsets[static_cast<std::size_t>(f)]);
    for_each_neighbour(f, [&](int g, float length) {
      faces.values[slot] = g;
      neighbours.edge_lengths[slot++] = length;
    });
  }
  return neighbours;
}

}  // namespace patchseg
