#pragma once
// Whether a patch is a topological disk (paper section 3.2: harmonic map for
// disks, geodesic polar map otherwise), and its boundary loop when it is.

#include <vector>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

struct PatchTopology {
  int vertices = 0;  // vertices used by at least one face
  int edges = 0;
  int faces = 0;
  int components = 0;  // face components joined through shared edges
  int boundary_loops = 0;
  bool manifold = false;  // every edge in <= 2 consistently oriented faces,
                          // every vertex a single fan
  // With a manifold patch: each boundary loop as local vertices, traversed
  // with the patch on the left seen from the side its normals point to
  // (counter-clockwise seen from outside the mesh).
  std::vector<std::vector<int>> loops;

  int euler_characteristic() const { return vertices - edges + faces; }
  // Connected, manifold, one boundary loop, Euler characteristic 1.
  bool is_disk() const { return manifold && components == 1 && boundary_loops == 1 && euler_characteristic() == 1; }
};

// Topology of a small mesh (a patch); faces index its vertices. Cost
// O(F log F).
PatchTopology analyze_patch_topology(const TriangleMesh& patch);

}  // namespace patchseg
