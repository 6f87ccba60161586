#include "host/patch/patch_topology.hpp"

#include "host/core/disjoint_sets.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace patchseg {
namespace {

struct HalfEdge {
  std::int64_t key;  // undirected edge: min * n + max
  int from;
  int to;
  int face;
};

}  // namespace

PatchTopology analyze_patch_topology(const TriangleMesh& patch) {
  PatchTopology topo;
  const int n = patch.num_vertices();
  const int num_faces = patch.num_faces();
  topo.faces = num_faces;
  if (num_faces == 0) return topo;

  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * static_cast<std::size_t>(num_faces));
  std::vector<int> used(n, 0);
  for (int f = 0; f < num_faces; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = patch.faces(f, k);
      const int b = patch.faces(f, (k + 1) % 3);
      used[a] = 1;
      const std::int64_t key = static_cast<std::int64_t>(std::min(a, b)) * n + std::max(a, b);
      half_edges.push_back({key, a, b, f});
    }
  topo.vertices = std::accumulate(used.begin(), used.end(), 0);
  std::sort(half_edges.begin(), half_edges.end(),
            [](const HalfEdge& x, const HalfEdge& y) { return x.key != y.key ? x.key < y.key : x.face < y.face; });

  DisjointSets face_sets(num_faces);
  std::vector<int> vertex_faces(n, 0), vertex_interior_edges(n, 0), vertex_boundary_edges(n, 0);
  for (int f = 0; f < num_faces; ++f)
    for (int k = 0; k < 3; ++k) ++vertex_faces[patch.faces(f, k)];
  std::vector<int> boundary_next(n, -1);
  bool manifold = true;

  for (std::size_t i = 0; i < half_edges.size();) {
    std::size_t j = i;
    while (j < half_edges.size() && half_edges[j].key == half_edges[i].key) ++j;
    const std::size_t count = j - i;
    ++topo.edges;
    const HalfEdge& h = half_edges[i];
    for (auto other = half_edges.begin() + static_cast<std::ptrdiff_t>(i) + 1;
         other != half_edges.begin() + static_cast<std::ptrdiff_t>(j); ++other) {
      face_sets.unite(h.face, other->face);
    }
    if (count == 1) {
      ++vertex_boundary_edges[h.from];
      ++vertex_boundary_edges[h.to];
      if (boundary_next[h.from] >= 0) manifold = false;  // two boundary edges leave h.from
      boundary_next[h.from] = h.to;
    } else if (count == 2) {
      ++vertex_interior_edges[h.from];
      ++vertex_interior_edges[h.to];
      if (half_edges[i + 1].from == h.from) manifold = false;  // inconsistent orientation
    } else {
      manifold = false;
    }
    i = j;
  }
  for (int f = 0; f < num_faces; ++f)
    if (face_sets.find(f) == f) ++topo.components;

  // A single fan around a vertex has one more face than interior edges when it
  // is open (and then two boundary edges), as many when it is closed.
  for (int v = 0; v < n && manifold; ++v) {
    if (!used[v]) continue;
    const int fans_open = vertex_faces[v] - vertex_interior_edges[v];
    const bool closed = vertex_boundary_edges[v] == 0 && fans_open == 0;
    const bool open = vertex_boundary_edges[v] == 2 && fans_open == 1;
    if (!closed && !open) manifold = false;
  }
  topo.manifold = manifold;

  // Boundary loops, each starting at its smallest vertex.
  std::vector<char> visited(n, 0);
  for (int v = 0; v < n; ++v) {
    if (boundary_next[v] < 0 || visited[v]) continue;
    std::vector<int> loop;
    int w = v;
    while (w >= 0 && !visited[w]) {
      visited[w] = 1;
      loop.push_back(w);
      w = boundary_next[w];
    }
    ++topo.boundary_loops;
    if (manifold) topo.loops.push_back(std::move(loop));
  }
  return topo;
}

}  // namespace patchseg
