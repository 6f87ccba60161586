#pragma once
// What `patchseg info` reports about a mesh.

#include <Eigen/Core>

#include "host/mesh/mesh_validation.hpp"

namespace patchseg {

struct MeshStats {
  int vertices = 0;
  int faces = 0;
  int edges = 0;
  double area = 0.0;  // squared mesh units
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();
  int components = 0;
  int boundary_loops = 0;
  int euler_characteristic = 0;  // V - E + F
  int non_manifold_edges = 0;
  int non_manifold_vertices = 0;
  int degenerate_faces = 0;  // zero area or a repeated vertex
  int isolated_vertices = 0;
  bool manifold() const { return non_manifold_edges == 0 && non_manifold_vertices == 0; }
};

// Statistics of the file as written (the validated mesh's `input`).
MeshStats compute_mesh_stats(const ValidatedMesh& mesh);

}  // namespace patchseg
