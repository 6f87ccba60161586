#pragma once
// Geodesic polar map of a patch (paper section 3.2, after Masci et al. 2015),
// used when the patch is not a topological disk or its harmonic map folds:
// radius = geodesic distance / r_p, angle = the geodesic's direction at the
// centre rescaled from the cone angle to 2 pi.

#include "host/param/planar_map.hpp"
#include "host/patch/local_patch.hpp"

namespace patchseg {

// Fills `map` (kind kPolar, faces = the patch's faces) with
// uv = (d / r_p) (cos t, sin t), t = source_angle * 2 pi / total_angle, the
// centre at the origin. Vertices with a non-finite distance or angle get NaN.
// Vertices of the outer ring have d >= r_p and land outside the unit disk.
void geodesic_polar_map(const LocalPatch& patch, PlanarMap& map);

}  // namespace patchseg
