#pragma once
// Per-corner quantities of a triangle mesh shared by the cotangent Laplacian and
// the discrete curvature operators: interior angles, their cotangents and
// Meyer et al.'s mixed Voronoi areas ("Discrete differential-geometry operators
// for triangulated 2-manifolds", 2003), with a guard for degenerate triangles.

#include <Eigen/Core>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

struct CornerGeometryOptions {
  // A face is degenerate when 2 * area / (longest edge)^2 is below this ratio
  // (about the sine of its smallest angle for a sliver, 0 for a collinear or
  // repeated-vertex face). Degenerate faces keep their angles but get zero
  // cotangents and zero mixed areas, so they add nothing to stiffness or mass.
  double degenerate_shape_ratio = 1e-6;

  bool operator==(const CornerGeometryOptions&) const = default;
};

struct TriangleCornerGeometry {
  // Interior angle at each corner (corner k of face f is faces(f, k)), radians;
  // computed by atan2 so it is finite for every face (0, 0, pi when collinear).
  FaceData<Eigen::Vector3d> angle;
  // Cotangent of each corner's angle; 0 on degenerate faces.
  FaceData<Eigen::Vector3d> cotangent;
  // Mixed Voronoi area of each corner (squared mesh units): the Voronoi part of
  // the face for non-obtuse faces, else area/2 at the obtuse corner and area/4
  // at the others; 0 on degenerate faces. Each face's three sum to its area.
  FaceData<Eigen::Vector3d> mixed_area;
  // Face area, squared mesh units (the true area, also on degenerate faces).
  FaceData<double> area;
  // 1 where the face is degenerate.
  FaceData<unsigned char> degenerate;
  int num_degenerate = 0;
};

TriangleCornerGeometry compute_corner_geometry(const TriangleMesh& mesh, const CornerGeometryOptions& options = {});

// Sum of the corner mixed areas around each vertex (Meyer's A_mixed), squared
// mesh units; 0 for a vertex with no non-degenerate incident face.
VertexData<double> vertex_mixed_areas(const TriangleMesh& mesh, const TriangleCornerGeometry& geometry);

// One third of the area of each non-degenerate incident face (lumped
// barycentric mass), squared mesh units.
VertexData<double> vertex_barycentric_areas(const TriangleMesh& mesh, const TriangleCornerGeometry& geometry);

}  // namespace patchseg
