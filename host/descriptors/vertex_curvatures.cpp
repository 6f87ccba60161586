#include "host/descriptors/vertex_curvatures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/SparseCholesky>

#include "host/core/error.hpp"
#include "host/descriptors/position_smoothing.hpp"

namespace patchseg {
namespace {

// (M + t L) k_s = M k for each channel, t from the smoothing length.
void diffuse(const SurfaceGeometry& geometry, const CurvatureOptions& options, VertexCurvatures& c) {
  LaplaceBeltramiOptions lb_options;
  lb_options.corners = options.corners;
  const LaplaceBeltrami& lb = geometry.laplace_beltrami(lb_options);
  const int nv = geometry.mesh().num_vertices();
  double area = 0.0;
  for (int v = 0; v < nv; ++v) area += lb.unsupported[v] ? 0.0 : lb.mass[v];
  const double length = options.smoothing_length * std::sqrt(area);
  const double t = length * length / 4.0;
  Eigen::SparseMatrix<double> system = t * lb.stiffness;
  for (int v = 0; v < nv; ++v) system.coeffRef(v, v) += lb.mass[v];
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(system);
  if (solver.info() != Eigen::Success) {
    throw DegenerateMeshError(
        "the curvatures cannot be smoothed: the diffusion system of the mesh is not positive definite");
  }
  for (VertexData<double>* channel : {&c.minimal, &c.maximal, &c.mean, &c.gaussian}) {
    Eigen::VectorXd rhs(nv);
    for (int v = 0; v < nv; ++v) rhs[v] = lb.mass[v] * (*channel)[v];
    const Eigen::VectorXd smoothed = solver.solve(rhs);
    for (int v = 0; v < nv; ++v) (*channel)[v] = smoothed[v];
  }
}

}  // namespace

VertexCurvatures vertex_curvatures(const TriangleMesh& mesh, const CurvatureOptions& options) {
  const SurfaceGeometry geometry(mesh);
  return vertex_curvatures(geometry, options);
}

VertexCurvatures vertex_curvatures(const SurfaceGeometry& geometry, const CurvatureOptions& options) {
  if (options.taubin_steps > 0) {
    TriangleMesh smoothed = geometry.mesh();
    TaubinOptions taubin;
    taubin.steps = options.taubin_steps;
    smoothed.vertices = taubin_smoothed_positions(geometry.mesh(), geometry.topology(), taubin);
    CurvatureOptions on_smoothed = options;
    on_smoothed.taubin_steps = 0;
    return vertex_curvatures(SurfaceGeometry(smoothed), on_smoothed);
  }
  const TriangleMesh& mesh = geometry.mesh();
  const int nv = mesh.num_vertices();
  const TriangleCornerGeometry& g = geometry.corners(options.corners);
  const VertexData<double> area = vertex_mixed_areas(mesh, g);
  const MeshTopology& topology = geometry.topology();

  std::vector<double> angle_sum(nv, 0.0);
  std::vector<Eigen::Vector3d> laplace(nv, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> normal(nv, Eigen::Vector3d::Zero());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) p[k] = mesh.vertex(mesh.faces(f, k));
    for (int k = 0; k < 3; ++k) angle_sum[mesh.faces(f, k)] += g.angle[f][k];
    if (g.degenerate[f]) continue;
    const Eigen::Vector3d face_normal2 = (p[1] - p[0]).cross(p[2] - p[0]);  // 2 area n
    for (int k = 0; k < 3; ++k) {
      normal[mesh.faces(f, k)] += face_normal2;
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      const Eigen::Vector3d d = g.cotangent[f][k] * (p[a] - p[b]);
      laplace[mesh.faces(f, a)] += d;
      laplace[mesh.faces(f, b)] -= d;
    }
  }

  std::vector<unsigned char> boundary(nv, 0);
  for (int e = 0; e < topology.num_edges(); ++e)
    if (topology.edge_faces.row_size(e) != 2) {
      boundary[topology.edges(e, 0)] = 1;
      boundary[topology.edges(e, 1)] = 1;
    }

  VertexCurvatures c;
  c.minimal = VertexData<double>(nv, 0.0);
  c.maximal = VertexData<double>(nv, 0.0);
  c.mean = VertexData<double>(nv, 0.0);
  c.gaussian = VertexData<double>(nv, 0.0);
  c.extrapolated = VertexData<unsigned char>(nv, 0);
  std::vector<unsigned char> evaluated(nv, 0);
  for (int v = 0; v < nv; ++v) {
    if (boundary[v] || !(area[v] > 0.0)) continue;
    const double k_gauss = (2.0 * std::numbers::pi - angle_sum[v]) / area[v];
    const Eigen::Vector3d k_vec = laplace[v] / (2.0 * area[v]);
    const double n_norm = normal[v].norm();
    const double h = n_norm > 0.0 ? 0.5 * k_vec.dot(normal[v]) / n_norm : 0.0;
    const double root = std::sqrt(std::max(h * h - k_gauss, 0.0));
    c.gaussian[v] = k_gauss;
    c.mean[v] = h;
    c.minimal[v] = h - root;
    c.maximal[v] = h + root;
    evaluated[v] = 1;
  }
  // Boundary and unsupported vertices: mean of the evaluated one-ring.
  for (int v = 0; v < nv; ++v) {
    if (evaluated[v]) continue;
    c.extrapolated[v] = 1;
    int count = 0;
    double sums[4] = {0, 0, 0, 0};
    for (const int* u = topology.vertex_neighbors.row_begin(v); u != topology.vertex_neighbors.row_end(v); ++u)
      if (evaluated[*u]) {
        sums[0] += c.minimal[*u];
        sums[1] += c.maximal[*u];
        sums[2] += c.mean[*u];
        sums[3] += c.gaussian[*u];
        ++count;
      }
    if (count == 0 || !(area[v] > 0.0)) continue;
    c.minimal[v] = sums[0] / count;
    c.maximal[v] = sums[1] / count;
    c.mean[v] = sums[2] / count;
    c.gaussian[v] = sums[3] / count;
  }
  if (options.smoothing_length > 0.0 && nv > 0) diffuse(geometry, options, c);
  return c;
}

}  // namespace patchseg
