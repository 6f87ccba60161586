#include "host/mesh/loop_subdivision.hpp"

#include <cmath>
#include <numbers>

namespace patchseg {

LoopSubdivision loop_subdivide(const TriangleMesh& mesh) {
  const MeshTopology topo = build_topology(mesh);
  const int nv = mesh.num_vertices();
  const int nf = mesh.num_faces();
  const int ne = topo.num_edges();

  LoopSubdivision out;
  out.mesh.vertices.resize(nv + ne, 3);
  out.parent_vertex = VertexData<int>(nv + ne, -1);
  out.parent_edge = VertexData<int>(nv + ne, -1);

  // An edge with other than two faces is a crease: it and its vertices follow
  // the boundary rules, so open and non-manifold meshes stay well defined.
  std::vector<int> crease_count(nv, 0);
  std::vector<Eigen::Vector3d> crease_sum(nv, Eigen::Vector3d::Zero());
  for (int e = 0; e < ne; ++e) {
    if (topo.edge_faces.row_size(e) == 2) continue;
    const int a = topo.edges(e, 0), b = topo.edges(e, 1);
    ++crease_count[a];
    ++crease_count[b];
    crease_sum[a] += mesh.vertex(b);
    crease_sum[b] += mesh.vertex(a);
  }

  for (int v = 0; v < nv; ++v) {
    out.parent_vertex[v] = v;
    const Eigen::Vector3d p = mesh.vertex(v);
    Eigen::Vector3d q = p;
    const int n = topo.vertex_neighbors.row_size(v);
    if (crease_count[v] == 2) {
      q = 0.75 * p + 0.125 * crease_sum[v];
    } else if (crease_count[v] == 0 && n > 0) {
      // Warren's weights.
      const double beta = n == 3 ? 3.0 / 16.0 : 3.0 / (8.0 * n);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const int* w = topo.vertex_neighbors.row_begin(v); w != topo.vertex_neighbors.row_end(v); ++w)
        sum += mesh.vertex(*w);
      q = (1.0 - n * beta) * p + beta * sum;
    }  // Corners (one or three or more crease edges) stay where they are.
    out.mesh.vertices.row(v) = q.transpose();
  }

  for (int e = 0; e < ne; ++e) {
    const int a = topo.edges(e, 0), b = topo.edges(e, 1);
    Eigen::Vector3d q = 0.5 * (mesh.vertex(a) + mesh.vertex(b));
    if (topo.edge_faces.row_size(e) == 2) {
      Eigen::Vector3d opposite = Eigen::Vector3d::Zero();
      for (const int* f = topo.edge_faces.row_begin(e); f != topo.edge_faces.row_end(e); ++f)
        for (int k = 0; k < 3; ++k)
          if (mesh.faces(*f, k) != a && mesh.faces(*f, k) != b) opposite += mesh.vertex(mesh.faces(*f, k));
      q = 0.375 * (mesh.vertex(a) + mesh.vertex(b)) + 0.125 * opposite;
    }
    out.mesh.vertices.row(nv + e) = q.transpose();
    out.parent_edge[nv + e] = e;
  }

  out.mesh.faces.resize(4 * nf, 3);
  out.parent_face = FaceData<int>(4 * nf);
  for (int f = 0; f < nf; ++f) {
    const int a = mesh.faces(f, 0), b = mesh.faces(f, 1), c = mesh.faces(f, 2);
    const int ab = nv + topo.face_edges(f, 0), bc = nv + topo.face_edges(f, 1), ca = nv + topo.face_edges(f, 2);
    out.mesh.faces.row(4 * f + 0) << a, ab, ca;
    out.mesh.faces.row(4 * f + 1) << ab, b, bc;
    out.mesh.faces.row(4 * f + 2) << ca, bc, c;
    out.mesh.faces.row(4 * f + 3) << ab, bc, ca;
    for (int k = 0; k < 4; ++k) out.parent_face[4 * f + k] = f;
  }
  return out;
}

}  // namespace patchseg
