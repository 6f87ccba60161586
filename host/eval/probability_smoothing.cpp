#include "host/eval/probability_smoothing.hpp"

#include <algorithm>
#include <string>

#include "host/core/error.hpp"
#include "host/eval/face_neighbours.hpp"
#include "host/mesh/mesh_topology.hpp"

namespace patchseg {
namespace {

void check_arguments(const char* what, int count, std::size_t rows, int iterations) {
  if (iterations < 0) throw Error("smoothing iterations must be >= 0, not " + std::to_string(iterations));
  if (rows != static_cast<std::size_t>(count))
    throw Error("probability smoothing: " + std::to_string(rows) + " rows of probabilities for " +
                std::to_string(count) + " " + what);
}

// The iteration both smoothings share. `weights` runs parallel to
// neighbours.values; an element without neighbours keeps its own.
void smooth_over_neighbours(const AdjacencyList& neighbours, const std::vector<float>& weights,
                            std::vector<float>& probabilities, int classes, int iterations) {
  const int n = static_cast<int>(neighbours.offsets.size()) - 1;
  std::vector<float> next(probabilities.size());
  for (int it = 0; it < iterations; ++it) {
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      float* out = next.data() + static_cast<std::size_t>(i) * classes;
      const float* own = probabilities.data() + static_cast<std::size_t>(i) * classes;
      std::fill(out, out + classes, 0.0f);
      float total_weight = 0.0f;
      for (int k = neighbours.offsets[i]; k < neighbours.offsets[i + 1]; ++k) {
        const float w = weights[static_cast<std::size_t>(k)];
        const float* theirs = probabilities.data() + static_cast<std::size_t>(neighbours.values[k]) * classes;
        for (int c = 0; c < classes; ++c) out[c] += w * theirs[c];
        total_weight += w;
      }
      if (total_weight <= 0.0f) {
        std::copy(own, own + classes, out);
        continue;
      }
      const float neighbour_weight = 0.5f / total_weight;
      for (int c = 0; c < classes; ++c) out[c] = 0.5f * own[c] + neighbour_weight * out[c];
    }
    probabilities.swap(next);
  }
}

}  // namespace

void smooth_vertex_probabilities(const TriangleMesh& mesh, VertexProbabilities& probabilities, int iterations) {
  check_arguments("vertices", mesh.num_vertices(), probabilities.rows(), iterations);
  if (iterations == 0) return;
  const MeshTopology topology = build_topology(mesh);
  const std::vector<float> unit(topology.vertex_neighbors.values.size(), 1.0f);
  smooth_over_neighbours(topology.vertex_neighbors, unit, probabilities.values(), probabilities.classes(), iterations);
}

void smooth_face_probabilities(const TriangleMesh& mesh, FaceProbabilities& probabilities, int iterations) {
  const int nf = mesh.num_faces();
  check_arguments("faces", nf, probabilities.rows(), iterations);
  if (iterations == 0) return;
  const FaceNeighbours neighbours = face_neighbours(mesh);
  smooth_over_neighbours(neighbours.faces, neighbours.edge_lengths, probabilities.values(), probabilities.classes(),
                         iterations);
}

}  // namespace patchseg
