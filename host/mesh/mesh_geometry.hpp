#pragma once
// Per-face geometric quantities of a triangle mesh.

#include <limits>
#include <vector>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

// Area of each face, in squared mesh units.
FaceData<double> face_areas(const TriangleMesh& mesh);
// Sum of the face areas.
double total_area(const TriangleMesh& mesh);
// Unit normal of each face (zero for zero-area faces), from the corner order.
FaceData<Eigen::Vector3d> face_normals(const TriangleMesh& mesh);
// Area-weighted unit normal of each vertex: the normalized sum of its faces'
// area vectors (zero where those cancel or have no area).
VertexData<Eigen::Vector3d> vertex_normals(const TriangleMesh& mesh);
// Signed volume enclosed by the faces (positive when they face outward).
double signed_volume(const TriangleMesh& mesh);
// The same for some of the faces.
double signed_volume(const TriangleMesh& mesh, const std::vector<int>& faces);

// The bounding box of some vertices as a frame of unit diagonal around its
// centre, measured and applied without overflow for any finite coordinates,
// so that geometry in the frame cannot overflow or underflow whatever the
// file's unit of length (1e-6 or 1e38).
struct UnitFrame {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  // Half the box's diagonal (half, so that it stays finite for coordinates
  // up to the largest double): 0 for a point.
  double half_diagonal = 0.5;

  bool measurable() const { return half_diagonal > 0 && half_diagonal < std::numeric_limits<double>::infinity(); }
  double diagonal() const { return 2 * half_diagonal; }
  // (p - centre) / diagonal, clamped to +-1e150 so that a point far outside
  // the box stays finite.
  Eigen::Vector3d to_unit(const Eigen::Vector3d& p) const;
};
// The frame of positions.row(v) for v in `vertices` (half_diagonal 0 when there is none).
UnitFrame unit_frame(const Positions& positions, const std::vector<int>& vertices);

}  // namespace patchseg
