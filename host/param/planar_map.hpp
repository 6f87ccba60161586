#pragma once
// A patch mapped to the plane: one 2D point per patch vertex (the unit disk
// D of paper section 3.2, the patch centre at the origin) and the triangles
// over which the map is piecewise linear.

#include <Eigen/Core>
#include <cstdint>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

enum class PatchMapKind : std::uint8_t {
  kNone,      // no map (a patch without faces)
  kHarmonic,  // harmonic map onto the unit disk (disk patches)
  kPolar,     // geodesic polar map (other patches, and harmonic maps that fold)
};

const char* to_string(PatchMapKind kind);

struct PlanarMap {
  PatchMapKind kind = PatchMapKind::kNone;
  // Per patch vertex: position in the disk coordinates (mesh units divided by
  // r_p for the polar map); NaN where the map is undefined (a vertex the
  // geodesic solver did not reach).
  VertexData<Eigen::Vector2d> uv;
  // #MF by 3 patch vertex indices: the triangles the map is linear on. The
  // patch's own faces, or an intrinsic re-triangulation of the same vertices.
  Triangles faces;
  // Triangles of `faces` whose mapped signed area is <= 0 (folded or
  // degenerate); triangles with an undefined corner are not counted.
  int flipped_faces = 0;
};

// Number of triangles of `faces` with signed area <= 0 at `uv` (orientation
// counter-clockwise is positive); triangles with a non-finite corner are skipped.
int count_flipped_faces(const VertexData<Eigen::Vector2d>& uv, const Triangles& faces);

// Rotates every point of the map by `angle` radians counter-clockwise about the origin.
void rotate_planar_map(PlanarMap& map, double angle);

}  // namespace patchseg
