#include "host/mesh/mesh_stats.hpp"

#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_topology.hpp"

namespace patchseg {

MeshStats compute_mesh_stats(const ValidatedMesh& validated) {
  const TriangleMesh& mesh = validated.input;
  const MeshTopology topo = build_topology(mesh);
  MeshStats stats;
  stats.vertices = mesh.num_vertices();
  stats.faces = mesh.num_faces();
  stats.edges = topo.num_edges();
  stats.area = total_area(mesh);
  stats.bbox_min = mesh.vertices.colwise().minCoeff().transpose();
  stats.bbox_max = mesh.vertices.colwise().maxCoeff().transpose();
  stats.components = topo.num_components;
  stats.boundary_loops = static_cast<int>(topo.boundary_loops.size());
  stats.euler_characteristic = stats.vertices - stats.edges + stats.faces;
  for (int e = 0; e < topo.num_edges(); ++e) stats.non_manifold_edges += topo.edge_faces.row_size(e) > 2;
  for (int v = 0; v < mesh.num_vertices(); ++v) stats.isolated_vertices += topo.vertex_faces.row_size(v) == 0;
  for (const auto& issue : validated.issues) {
    if (issue.problem == MeshProblem::kNonManifoldVertex) stats.non_manifold_vertices = issue.count;
    if (issue.problem == MeshProblem::kZeroAreaFace || issue.problem == MeshProblem::kRepeatedVertexInFace)
      stats.degenerate_faces += issue.count;
  }
  return stats;
}

}  // namespace patchseg
