#pragma once
// Grid discretization of a mapped patch (paper section 3.2): for each cell
// centre of the R x R grid inscribed in the unit disk, the mapped triangle
// containing it and its barycentric coordinates. Layout and cell-centre
// convention are those of GridMaps (host/raster/grid_map.hpp).

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "host/param/planar_map.hpp"
#include "host/raster/grid_map.hpp"

namespace patchseg {

struct GridOptions {
  int resolution = 32;  // cells per side (the paper's 32 x 32)
  // A cell centre is inside a triangle when every barycentric coordinate is
  // >= -inside_tolerance, so centres on a shared edge are not lost to
  // rounding. Cells are given to the lowest-index triangle containing them.
  double inside_tolerance = 1e-12;

  bool operator==(const GridOptions&) const = default;
};

// Centre of grid cell (row, col) in the aligned disk coordinates.
Eigen::Vector2d grid_cell_center(int resolution, int row, int col);

// An all-empty GridMaps of `num_grids` grids (vertices -1, weights 0, centre
// vertices -1). Throws patchseg::Error on a non-positive resolution.
GridMaps make_empty_grid_maps(int num_grids, int resolution);

// Fills one grid: cell_vertices and cell_weights are R x R x 3 (row, column,
// corner), the slices of GridMaps for this grid. Triangles of map.faces with
// an undefined corner or zero mapped area are skipped; cells outside every
// triangle are left empty (-1, 0). `mesh_vertex` maps the map's vertex
// indices to the mesh's. Returns the number of covered cells.
int rasterize_grid_cells(const PlanarMap& map, const VertexData<int>& mesh_vertex, const GridOptions& options,
                         std::span<std::int32_t> cell_vertices, std::span<float> cell_weights);

}  // namespace patchseg
