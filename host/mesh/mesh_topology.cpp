#include "host/mesh/mesh_topology.hpp"

#include "host/core/build_counts.hpp"
#include "host/core/disjoint_sets.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace patchseg {
namespace {

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// Rows from (row, value) pairs, each row sorted and free of repeats.
AdjacencyList make_adjacency(int rows, std::vector<std::pair<int, int>> pairs) {
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  AdjacencyList list;
  list.offsets.assign(rows + 1, 0);
  for (const auto& [row, value] : pairs) ++list.offsets[row + 1];
  std::partial_sum(list.offsets.begin(), list.offsets.end(), list.offsets.begin());
  list.values.reserve(pairs.size());
  for (const auto& pair : pairs) list.values.push_back(pair.second);
  return list;
}

}  // namespace

MeshTopology build_topology(const TriangleMesh& mesh) {
  record_build(BuildKind::kTopology);
  const int nv = mesh.num_vertices();
  const int nf = mesh.num_faces();
  MeshTopology topo;

  std::unordered_map<std::uint64_t, int> edge_index;
  edge_index.reserve(static_cast<std::size_t>(nf) * 2);
  std::vector<std::array<int, 2>> edges;
  topo.face_edges.resize(nf, 3);
  std::vector<std::pair<int, int>> edge_face_pairs;
  edge_face_pairs.reserve(static_cast<std::size_t>(nf) * 3);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces(f, k);
      const int b = mesh.faces(f, (k + 1) % 3);
      const auto [it, inserted] = edge_index.try_emplace(edge_key(a, b), static_cast<int>(edges.size()));
      if (inserted) edges.push_back({std::min(a, b), std::max(a, b)});
      topo.face_edges(f, k) = it->second;
      edge_face_pairs.emplace_back(it->second, f);
    }
  }
  const int ne = static_cast<int>(edges.size());
  topo.edges.resize(ne, 2);
  for (int e = 0; e < ne; ++e) {
    topo.edges(e, 0) = edges[e][0];
    topo.edges(e, 1) = edges[e][1];
  }
  topo.edge_faces = make_adjacency(ne, std::move(edge_face_pairs));

  std::vector<std::pair<int, int>> vertex_face_pairs;
  std::vector<std::pair<int, int>> neighbor_pairs;
  vertex_face_pairs.reserve(static_cast<std::size_t>(nf) * 3);
  neighbor_pairs.reserve(static_cast<std::size_t>(ne) * 2);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) vertex_face_pairs.emplace_back(mesh.faces(f, k), f);
  for (int e = 0; e < ne; ++e) {
    neighbor_pairs.emplace_back(edges[e][0], edges[e][1]);
    neighbor_pairs.emplace_back(edges[e][1], edges[e][0]);
  }
  topo.vertex_faces = make_adjacency(nv, std::move(vertex_face_pairs));
  topo.vertex_neighbors = make_adjacency(nv, std::move(neighbor_pairs));

  // Components: faces joined through shared edges (and so shared vertices too,
  // since a vertex's faces share it); join through vertices to count bowties once.
  DisjointSets face_sets(nf);
  for (int v = 0; v < nv; ++v) {
    const int* first = topo.vertex_faces.row_begin(v);
    for (const int* f = first; f != topo.vertex_faces.row_end(v); ++f) face_sets.unite(*first, *f);
  }
  topo.face_component = FaceData<int>(nf, -1);
  std::vector<int> root_component(nf, -1);
  for (int f = 0; f < nf; ++f) {
    const int root = face_sets.find(f);
    if (root_component[root] < 0) root_component[root] = topo.num_components++;
    topo.face_component[f] = root_component[root];
  }
  topo.vertex_component = VertexData<int>(nv, -1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) topo.vertex_component[mesh.faces(f, k)] = topo.face_component[f];

  // Boundary loops: follow each boundary edge in its face's direction, from a
  // vertex to the next; only vertices with exactly one outgoing boundary edge
  // are followed through, so non-manifold boundary vertices end a chain.
  std::vector<int> next_on_boundary(nv, -1);
  std::vector<int> outgoing_count(nv, 0);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      if (topo.edge_faces.row_size(topo.face_edges(f, k)) != 1) continue;
      const int a = mesh.faces(f, k);
      next_on_boundary[a] = mesh.faces(f, (k + 1) % 3);
      ++outgoing_count[a];
    }
  }
  std::vector<char> visited(nv, 0);
  for (int start = 0; start < nv; ++start) {
    if (next_on_boundary[start] < 0 || visited[start] || outgoing_count[start] != 1) continue;
    std::vector<int> loop;
    int v = start;
    while (v >= 0 && !visited[v] && outgoing_count[v] == 1) {
      visited[v] = 1;
      loop.push_back(v);
      v = next_on_boundary[v];
    }
    if (v == start) topo.boundary_loops.push_back(std::move(loop));
  }
  return topo;
}

}  // namespace patchseg
