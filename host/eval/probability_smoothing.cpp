#include "host/eval/probability_smoothing.hpp"

#include <algorithm>
#include <string>

#include "host/core/error.hpp"
#include "host/mesh/mesh_topology.hpp"

namespace patchseg {

void smooth_vertex_probabilities(const TriangleMesh& mesh, std::vector<float>& probabilities, int classes,
                                 int iterations) {
  const int n = mesh.num_vertices();
  if (iterations < 0) throw Error("smoothing iterations must be >= 0, not " + std::to_string(iterations));
  if (classes < 1 || probabilities.size() != static_cast<std::size_t>(n) * classes)
    throw Error("smoothing: " + std::to_string(probabilities.size()) + " probabilities for " + std::to_string(n) +
                " vertices of " + std::to_string(classes) + " classes");
  if (iterations == 0) return;
  const MeshTopology topology = build_topology(mesh);
  std::vector<float> next(probabilities.size());
  for (int it = 0; it < iterations; ++it) {
    for (int v = 0; v < n; ++v) {
      float* out = next.data() + static_cast<std::size_t>(v) * classes;
      const float* own = probabilities.data() + static_cast<std::size_t>(v) * classes;
      const int degree = topology.vertex_neighbors.row_size(v);
      if (degree == 0) {  // an isolated vertex keeps its own
        std::copy(own, own + classes, out);
        continue;
      }
      std::fill(out, out + classes, 0.0f);
      for (const int* u = topology.vertex_neighbors.row_begin(v); u != topology.vertex_neighbors.row_end(v); ++u) {
        const float* theirs = probabilities.data() + static_cast<std::size_t>(*u) * classes;
        for (int c = 0; c < classes; ++c) out[c] += theirs[c];
      }
      const float neighbour_weight = 0.5f / static_cast<float>(degree);
      for (int c = 0; c < classes; ++c) out[c] = 0.5f * own[c] + neighbour_weight * out[c];
    }
    probabilities.swap(next);
  }
}

}  // namespace patchseg
