#pragma once
// The faces across each edge of every face, with the edge's length: the
// neighbourhood over which face probabilities are smoothed and face labels
// are regularized (host/eval/probability_smoothing.hpp, part_graph.hpp).

#include <vector>

#include "host/mesh/mesh_topology.hpp"
#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

struct FaceNeighbours {
  AdjacencyList faces;              // per face, the other faces on its edges (all of them on a non-manifold edge)
  std::vector<float> edge_lengths;  // parallel to faces.values: the length of the shared edge
};

FaceNeighbours face_neighbours(const TriangleMesh& mesh);

}  // namespace patchseg
