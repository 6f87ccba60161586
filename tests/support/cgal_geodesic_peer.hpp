#pragma once
// CGAL's Surface_mesh_shortest_path, the exact-geodesic peer that the ICH
// tests compare against and the ICH benchmark times beside ours.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <vector>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg::cgal_peer {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Traits = CGAL::Surface_mesh_shortest_path_traits<Kernel, CgalMesh>;
using ShortestPath = CGAL::Surface_mesh_shortest_path<Traits>;

// The same vertices (same indices) and faces in CGAL's mesh type.
inline CgalMesh to_cgal(const TriangleMesh& mesh) {
  CgalMesh out;
  std::vector<CgalMesh::Vertex_index> ids;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    ids.push_back(out.add_vertex(Kernel::Point_3(mesh.vertices(v, 0), mesh.vertices(v, 1), mesh.vertices(v, 2))));
  for (int f = 0; f < mesh.num_faces(); ++f)
    out.add_face(ids[mesh.faces(f, 0)], ids[mesh.faces(f, 1)], ids[mesh.faces(f, 2)]);
  return out;
}

}  // namespace patchseg::cgal_peer
