#include "host/patch/local_patch.hpp"

#include <algorithm>
#include <cmath>

#include "host/core/error.hpp"

namespace patchseg {

double patch_radius(double mesh_area, const PatchOptions& options) {
  if (!(mesh_area > 0.0) || !std::isfinite(mesh_area))
    throw DegenerateMeshError("the mesh's surface area is " + std::to_string(mesh_area) +
                              ", so it has no patch radius (it must be positive and finite)");
  if (!(options.area_divisor > 0.0) || !std::isfinite(options.area_divisor))
    throw Error("the patch radius divisor m must be positive and finite, not " + std::to_string(options.area_divisor));
  return std::sqrt(mesh_area / options.area_divisor);
}

int LocalPatch::num_inside() const {
  int count = 0;
  for (double d : distance)
    if (d < radius) ++count;
  return count;
}

double patch_geodesic_reach(const TriangleMesh& mesh, const MeshTopology& topology, double radius) {
  double longest = 0.0;
  for (int e = 0; e < topology.num_edges(); ++e)
    longest = std::max(longest, (mesh.vertex(topology.edges(e, 0)) - mesh.vertex(topology.edges(e, 1))).norm());
  // A vertex of a face with an inside vertex u is at most |edge| beyond d(u).
  return radius + longest * (1.0 + 1e-9);
}

void extract_patch(const TriangleMesh& mesh, const MeshTopology& topology, const GeodesicResult& geodesics,
                   double radius, LocalPatch& patch, std::vector<int>& scratch) {
  const int num_vertices = mesh.num_vertices();
  const int center = geodesics.source;
  if (center < 0 || center >= num_vertices)
    throw Error("a patch centred on vertex " + std::to_string(center) + ", which is not in the mesh");
  if (static_cast<int>(geodesics.distance.size()) != num_vertices)
    throw Error("a patch from geodesics of " + std::to_string(geodesics.distance.size()) + " distances for a mesh of " +
                std::to_string(num_vertices) + " vertices");
  if (static_cast<int>(scratch.size()) != num_vertices) scratch.assign(num_vertices, -1);

  patch.center_vertex = center;
  patch.radius = radius;
  patch.total_angle = geodesics.total_angle;

  // Closed star of the inside vertices, as mesh faces in increasing order.
  std::vector<int>& faces = patch.mesh_face.values();
  faces.clear();
  for (int v = 0; v < num_vertices; ++v) {
    if (!(geodesics.distance[v] < radius) && v != center) continue;
    faces.insert(faces.end(), topology.vertex_faces.row_begin(v), topology.vertex_faces.row_end(v));
  }
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());

  // Local vertices: the centre first, then the others in increasing mesh index.
  std::vector<int>& verts = patch.mesh_vertex.values();
  verts.clear();
  verts.push_back(center);
  scratch[center] = 0;
  for (int f : faces)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.faces(f, k);
      if (scratch[v] < 0) {
        scratch[v] = 1;  // mark; the final index is set after sorting
        verts.push_back(v);
      }
    }
  std::sort(verts.begin() + 1, verts.end());
  const int n = static_cast<int>(verts.size());
  for (int i = 0; i < n; ++i) scratch[verts[i]] = i;

  patch.mesh.vertices.resize(n, 3);
  patch.distance.values().resize(n);
  patch.source_angle.values().resize(n);
  for (int i = 0; i < n; ++i) {
    const int v = verts[i];
    patch.mesh.vertices.row(i) = mesh.vertices.row(v);
    patch.distance[i] = v == center ? 0.0 : geodesics.distance[v];
    patch.source_angle[i] = geodesics.source_angle[v];
  }
  const int num_faces = static_cast<int>(faces.size());
  patch.mesh.faces.resize(num_faces, 3);
  for (int f = 0; f < num_faces; ++f)
    for (int k = 0; k < 3; ++k) patch.mesh.faces(f, k) = scratch[mesh.faces(faces[f], k)];

  for (int v : verts) scratch[v] = -1;
}

}  // namespace patchseg
