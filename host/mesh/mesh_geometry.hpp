#pragma once
// Per-face geometric quantities of a triangle mesh.

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

// Area of each face, in squared mesh units.
FaceData<double> face_areas(const TriangleMesh& mesh);
// Sum of the face areas.
double total_area(const TriangleMesh& mesh);
// Unit normal of each face (zero for zero-area faces), from the corner order.
FaceData<Eigen::Vector3d> face_normals(const TriangleMesh& mesh);
// Signed volume enclosed by the faces (positive when they face outward).
double signed_volume(const TriangleMesh& mesh);

}  // namespace patchseg
