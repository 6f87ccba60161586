#pragma once
// The Mobius automorphism of the unit disk that moves a chosen point to the
// origin: z -> (z - a) / (1 - conj(a) z). It maps the unit circle onto
// itself, keeps orientation and is conformal, so it re-centres a harmonic map
// on the patch's centre vertex (the pole of the polar system).

#include <Eigen/Core>

#include "host/param/planar_map.hpp"

namespace patchseg {

// The image of z under the automorphism sending `a` (|a| < 1) to 0.
Eigen::Vector2d mobius_disk_map(const Eigen::Vector2d& z, const Eigen::Vector2d& a);

// Applies the automorphism sending map.uv[center] to 0 to every defined point.
// Throws patchseg::Error unless |map.uv[center]| < 1.
void mobius_center(PlanarMap& map, int center);

}  // namespace patchseg
