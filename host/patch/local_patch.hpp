#pragma once
// The local geodesic patch of one vertex (paper section 3.2, "Patch
// extraction"): the vertices closer than r_p = sqrt(area / m) in geodesic
// distance and the faces around them, copied into a small mesh of its own.

#include <vector>

#include "host/geodesic/ich_geodesic.hpp"
#include "host/mesh/mesh_topology.hpp"

namespace patchseg {

struct PatchOptions {
  // m of the paper: the patch radius is sqrt(mesh area / m). The paper uses
  // 1000; on coarse meshes (about 750 vertices) that gives patches about one
  // vertex ring wide, so smaller values (30 to 60) are worth measuring.
  double area_divisor = 1000.0;
};

// r_p = sqrt(mesh_area / options.area_divisor), in mesh units. Throws
// patchseg::Error unless both are positive and finite.
double patch_radius(double mesh_area, const PatchOptions& options = {});

struct LocalPatch {
  int center_vertex = -1;  // mesh index of the patch's centre (the pole)
  double radius = 0.0;     // r_p, mesh units
  // The patch as a mesh of its own: local vertex 0 is the centre; faces keep
  // the mesh's orientation and are in increasing mesh face index.
  TriangleMesh mesh;
  VertexData<int> mesh_vertex;  // local vertex -> mesh vertex
  FaceData<int> mesh_face;      // local face -> mesh face
  // Per local vertex: geodesic distance from the centre (mesh units, +inf if
  // the solver did not reach it) and its direction at the centre (the
  // solver's source_angle, radians in [0, total_angle), NaN at the centre).
  VertexData<double> distance;
  VertexData<double> source_angle;
  double total_angle = 0.0;  // cone angle at the centre, radians

  int num_inside() const;  // local vertices with distance < radius
};

// Fills `patch` with the patch of `geodesics.source`. The vertex set is every
// vertex with d < radius; the face set is their closed star: every face with
// at least one such vertex (so the outer ring of vertices, d >= radius, is
// part of the patch mesh). `geodesics` must come from a solve whose
// max_distance reaches that ring (see patch_geodesic_reach). `patch` is
// reused: its buffers keep their capacity. `scratch` is a per-thread buffer
// of #V ints that must be all -1 on entry and is left so.
void extract_patch(const TriangleMesh& mesh, const MeshTopology& topology, const GeodesicResult& geodesics,
                   double radius, LocalPatch& patch, std::vector<int>& scratch);

// Geodesic distance the solver must reach so that every vertex of every
// patch of radius `radius` has a distance: radius plus the longest mesh edge.
double patch_geodesic_reach(const TriangleMesh& mesh, const MeshTopology& topology, double radius);

}  // namespace patchseg
