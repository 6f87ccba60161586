#include "host/grid_maps/flow_field.hpp"

#include <algorithm>
#include <limits>

#include "host/core/error.hpp"
#include "host/geometry/dirichlet_solve.hpp"

namespace patchseg {

VertexData<FlowRole> flow_sources_and_sinks(const TriangleMesh& mesh, const MeshTopology& topology,
                                            const VertexData<double>& scalar, const FlowSourceSinkOptions& options) {
  const int n = mesh.num_vertices();
  if (static_cast<int>(scalar.size()) != n)
    throw Error("the flow field's scalar has " + std::to_string(scalar.size()) + " values for " + std::to_string(n) +
                " vertices");
  const int nc = topology.num_components;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> lo(nc, inf), hi(nc, -inf);
  for (int v = 0; v < n; ++v) {
    const int c = topology.vertex_component[v];
    if (c < 0) continue;
    if (!std::isfinite(scalar[v]))
      throw DegenerateMeshError("the average geodesic distance of vertex " + std::to_string(v) +
                                " is not a finite number, so the flow field has no sources and sinks");
    lo[c] = std::min(lo[c], scalar[v]);
    hi[c] = std::max(hi[c], scalar[v]);
  }
  VertexData<FlowRole> role(n, FlowRole::kFree);
  for (int v = 0; v < n; ++v) {
    const int c = topology.vertex_component[v];
    if (c < 0) continue;
    const double range = hi[c] - lo[c];
    const double s = scalar[v];
    if (s <= lo[c] + options.source_tolerance * range) {
      role[v] = FlowRole::kSource;
      continue;
    }
    if ((s - lo[c]) < options.sink_min_level * range) continue;
    bool local_max = true;
    for (const int* w = topology.vertex_neighbors.row_begin(v); w != topology.vertex_neighbors.row_end(v); ++w)
      if (scalar[*w] > s) {
        local_max = false;
        break;
      }
    if (local_max) role[v] = FlowRole::kSink;
  }
  return role;
}

FaceData<Eigen::Vector3d> face_gradients(const TriangleMesh& mesh, const VertexData<double>& values) {
  FaceData<Eigen::Vector3d> gradient(mesh.num_faces(), Eigen::Vector3d::Zero());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int i = mesh.faces(f, 0), j = mesh.faces(f, 1), k = mesh.faces(f, 2);
    const Eigen::Vector3d pi = mesh.vertex(i), pj = mesh.vertex(j), pk = mesh.vertex(k);
    const Eigen::Vector3d area_normal = (pj - pi).cross(pk - pi);  // |.| = 2A
    const double twice_area_sq = area_normal.squaredNorm();
    if (!(twice_area_sq > 0.0)) continue;
    // grad u = sum_i u_i (N x e_i) / (2A), e_i the edge opposite i (counter-clockwise),
    // with N the unit normal: here N * 2A = area_normal.
    const Eigen::Vector3d g = values[i] * area_normal.cross(pk - pj) + values[j] * area_normal.cross(pi - pk) +
                              values[k] * area_normal.cross(pj - pi);
    gradient[f] = g / twice_area_sq;
  }
  return gradient;
}

FlowField solve_flow_field(const TriangleMesh& mesh, const MeshTopology& topology,
                           const Eigen::SparseMatrix<double>& laplacian, const VertexData<FlowRole>& role) {
  const int n = mesh.num_vertices();
  if (static_cast<int>(role.size()) != n)
    throw Error("the flow field has " + std::to_string(role.size()) + " vertex roles for " + std::to_string(n) +
                " vertices");
  if (laplacian.rows() != n || laplacian.cols() != n)
    throw Error("the flow field has a " + std::to_string(laplacian.rows()) + " by " + std::to_string(laplacian.cols()) +
                " stiffness for " + std::to_string(n) + " vertices");
  const int nc = topology.num_components;
  std::vector<char> has_source(nc, 0), has_sink(nc, 0);
  for (int v = 0; v < n; ++v) {
    const int c = topology.vertex_component[v];
    if (c < 0) continue;
    if (role[v] == FlowRole::kSource) has_source[c] = 1;
    if (role[v] == FlowRole::kSink) has_sink[c] = 1;
  }
  FlowField field;
  field.role = role;
  field.potential = VertexData<double>(n, 0.0);
  std::vector<int> unknown(n, -1);
  int num_unknowns = 0;
  for (int v = 0; v < n; ++v) {
    const int c = topology.vertex_component[v];
    const bool active = c >= 0 && has_source[c] && has_sink[c];
    if (!active) continue;
    if (role[v] == FlowRole::kSink)
      field.potential[v] = 1.0;
    else if (role[v] == FlowRole::kFree)
      unknown[v] = num_unknowns++;
  }
  Eigen::MatrixXd potential = Eigen::Map<const Eigen::VectorXd>(field.potential.data(), n);
  if (!solve_dirichlet(laplacian, unknown, num_unknowns, potential))
    throw DegenerateMeshError("the flow field's potential could not be solved for on this mesh");
  for (int v = 0; v < n; ++v) field.potential[v] = potential(v, 0);
  field.gradient = face_gradients(mesh, field.potential);
  return field;
}

FlowField compute_flow_field(const SurfaceGeometry& geometry, const VertexData<double>& scalar,
                             const FlowSourceSinkOptions& options, const LaplaceBeltramiOptions& laplacian) {
  const TriangleMesh& mesh = geometry.mesh();
  const MeshTopology& topology = geometry.topology();
  return solve_flow_field(mesh, topology, geometry.laplace_beltrami(laplacian).stiffness,
                          flow_sources_and_sinks(mesh, topology, scalar, options));
}

}  // namespace patchseg
