#pragma once
// Meshes with known geometry, for tests, benchmarks and the default demo.

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

// Planar grid in z = 0 of (nx + 1) x (ny + 1) vertices over [0, width] x [0, height],
// each cell split by its diagonal; `jitter` in [0, 0.45] moves interior vertices by up to
// that fraction of a cell (seeded), giving irregular, partly obtuse triangles;
// up to 0.25 no triangle folds over, above it neighbours can cross and some do.
TriangleMesh make_plane_grid(int nx, int ny, double width, double height, double jitter = 0.0, unsigned seed = 1);
// Open cylinder of `radius` around the z axis from z = 0 to z = height, with
// `around` vertices per ring and `rings` + 1 rings.
TriangleMesh make_cylinder(double radius, double height, int around, int rings);
// Open cone with apex at the origin opening along +z: slant length `slant`,
// half-angle `half_angle` (radians), `around` vertices per ring, `rings` rings
// (the apex is one vertex).
TriangleMesh make_cone(double half_angle, double slant, int around, int rings);
// Icosphere of `radius`: an icosahedron subdivided `levels` times, vertices on the sphere.
TriangleMesh make_icosphere(double radius, int levels);

}  // namespace patchseg
