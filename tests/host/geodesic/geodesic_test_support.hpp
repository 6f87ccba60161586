#pragma once
// Shared by the geodesic tests: tolerances (defined once) and small reference
// computations.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "host/mesh/mesh_topology.hpp"

namespace patchseg::test {

// Exact geodesics on developable meshes (plane, cylinder, cone): relative error.
inline constexpr double kExactRelTol = 1e-9;
// Agreement with CGAL's Surface_mesh_shortest_path on real meshes: relative error.
inline constexpr double kCgalRelTol = 1e-6;
// Slack for the bounds (never below the chord, never above the edge graph).
inline constexpr double kBoundRelTol = 1e-12;

// |a - b| measured against the larger of b and `scale` (so that near-zero
// distances compare at the scale of the mesh).
inline double rel_diff(double a, double b, double scale) { return std::abs(a - b) / std::max(std::abs(b), scale); }

// Shortest paths along mesh edges (Dijkstra).
inline std::vector<double> edge_dijkstra(const TriangleMesh& mesh, int source) {
  const MeshTopology topo = build_topology(mesh);
  std::vector<double> dist(mesh.num_vertices(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[source] = 0;
  queue.push({0.0, source});
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    for (const int* n = topo.vertex_neighbors.row_begin(v); n != topo.vertex_neighbors.row_end(v); ++n) {
      const double dn = d + (mesh.vertex(v) - mesh.vertex(*n)).norm();
      if (dn < dist[*n]) {
        dist[*n] = dn;
        queue.push({dn, *n});
      }
    }
  }
  return dist;
}

inline double mean_edge_length(const TriangleMesh& mesh) {
  double sum = 0;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) sum += (mesh.vertex(mesh.faces(f, k)) - mesh.vertex(mesh.faces(f, (k + 1) % 3))).norm();
  return sum / (3.0 * mesh.num_faces());
}

inline double polyline_length(const std::vector<Eigen::Vector3d>& path) {
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

}  // namespace patchseg::test
