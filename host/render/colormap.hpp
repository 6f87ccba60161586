#pragma once
// Colour maps for scalar fields drawn on meshes.

#include "host/render/rgb_image.hpp"

namespace patchseg {

// Viridis at x in [0, 1] (clamped; a non-finite x maps to 0), sampled at
// 0, 0.25, 0.5, 0.75 and 1 and interpolated linearly.
Rgb viridis(double x);

}  // namespace patchseg
