#pragma once
// The faces around a patch's centre vertex in counter-clockwise order (seen
// from outside) and their corner angles: the centre's tangent plane unfolded,
// in which directions at the centre are measured.

#include <vector>

#include "host/patch/local_patch.hpp"

namespace patchseg {

struct CenterFan {
  // Per fan face, in counter-clockwise order: the patch face, its two other
  // corners (first = the one on the face's first edge leaving the centre,
  // i.e. the face's next corner after the centre), the unfolded angle of that
  // first edge and the corner angle at the centre.
  struct Wedge {
    int face = -1;
    int first = -1;
    int second = -1;
    double start_angle = 0.0;
    double corner_angle = 0.0;
  };
  std::vector<Wedge> wedges;
  double total_angle = 0.0;  // sum of the corner angles (radians)
  // True when the fan closes around the centre; an open fan (centre on the
  // mesh boundary) starts at its first face and ends at its last.
  bool closed = false;
};

// Unfolds the fan of patch vertex 0. A closed fan starts at the incident face
// of lowest index (the convention of GeodesicResult::source_angle); an open
// one at its first face. Faces of a non-manifold centre that are not on the
// walk are left out.
CenterFan center_fan(const LocalPatch& patch);

}  // namespace patchseg
