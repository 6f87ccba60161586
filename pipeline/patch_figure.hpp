#pragma once
// A picture of one vertex's step from patch to grid map, for looking at what
// the method does: the geodesic patch on the whole mesh, the same close up
// (wireframe), and the patch's aligned planar map with the grid drawn over it
// (empty cells shaded, folded triangles red, the flow direction along +x).

#include <nlohmann/json.hpp>

#include "host/grid_maps/patch_grid_builder.hpp"
#include "host/render/rgb_image.hpp"

namespace patchseg::pipeline {

struct PatchFigure {
  RgbImage picture;        // three panels side by side, each panel_size square
  PatchGridRecord record;  // what the mapping step did
  double radius = 0.0;     // the patch's geodesic radius, in mesh units
  int boundary_loops = 0;  // of the patch
  int euler_characteristic = 0;
};

// Throws Error when `vertex` is not a vertex of `mesh` or belongs to no face.
PatchFigure draw_patch_figure(const TriangleMesh& mesh, int vertex, const PatchGridOptions& options,
                              int panel_size = 512);

// The figure's record as `patchseg patch` prints it: radius, patch size, map
// kind, folds, covered cells, where the flow direction came from.
nlohmann::json describe(const PatchFigure& figure);

}  // namespace patchseg::pipeline
