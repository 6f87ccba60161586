#pragma once
// Where each cell of each vertex's grid samples the surface: the three vertices
// of the triangle under the cell center and their barycentric weights. The
// rasterizer turns this and the per-vertex descriptors into the network input.

#include <cstdint>
#include <vector>

namespace patchseg {

struct GridMaps {
  int resolution = 32;  // cells per side (R)
  int num_grids = 0;    // one grid per patch centre vertex (N)
  // N x R x R x 3, row-major (grid, row, column, corner): vertex indices of the
  // triangle containing the cell centre; all three are -1 for an empty cell.
  std::vector<std::int32_t> cell_vertices;
  // N x R x R x 3, same layout: barycentric weights (sum 1; 0 for empty cells).
  std::vector<float> cell_weights;
  // N: the vertex each grid is centred on.
  std::vector<std::int32_t> center_vertex;

  std::size_t cells_per_grid() const { return static_cast<std::size_t>(resolution) * resolution; }
};

// Grid row r, column c has its centre at x = -s + (c + 0.5) * 2s / R,
// y = s - (r + 0.5) * 2s / R in the aligned disk coordinates, with
// s = 1 / sqrt(2) so the unit disk is the grid's circumcircle: row 0 is the top
// (+y), column 0 the left (-x); +x is the flow direction.

}  // namespace patchseg
