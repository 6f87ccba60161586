#include "host/descriptors/position_smoothing.hpp"

#include <string>

#include "host/core/error.hpp"
#include "host/mesh/mesh_geometry.hpp"

namespace patchseg {

Positions taubin_smoothed_positions(const TriangleMesh& mesh, const MeshTopology& topology,
                                    const TaubinOptions& options) {
  if (options.steps < 0) throw Error("Taubin smoothing: negative step count " + std::to_string(options.steps));
  if (!(options.lambda > 0.0 && options.lambda <= 1.0) || !(options.mu < -options.lambda))
    throw Error("Taubin smoothing: lambda must be in (0, 1] and mu below -lambda");
  TriangleMesh current = mesh;
  Positions& x = current.vertices;
  Positions next(x.rows(), 3);
  const int nv = mesh.num_vertices();
  for (int step = 0; step < 2 * options.steps; ++step) {
    const double factor = step % 2 == 0 ? options.lambda : options.mu;
    const VertexData<Eigen::Vector3d> normals = vertex_normals(current);
    for (int v = 0; v < nv; ++v) {
      const int count = topology.vertex_neighbors.row_size(v);
      if (count == 0) {
        next.row(v) = x.row(v);
        continue;
      }
      Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
      for (const int* u = topology.vertex_neighbors.row_begin(v); u != topology.vertex_neighbors.row_end(v); ++u)
        mean += x.row(*u);
      mean /= static_cast<double>(count);
      const Eigen::RowVector3d n = normals[v].transpose();
      next.row(v) = x.row(v) + factor * (mean - x.row(v)).dot(n) * n;
    }
    x.swap(next);
  }
  return x;
}

}  // namespace patchseg
