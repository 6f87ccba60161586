#include "host/grid_maps/grid_map_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "host/core/error.hpp"

namespace patchseg {
namespace {

// Half the side of the grid square inscribed in the unit disk.
const double kHalfSide = 1.0 / std::numbers::sqrt2;

}  // namespace

Eigen::Vector2d grid_cell_center(int resolution, int row, int col) {
  const double cell = 2.0 * kHalfSide / resolution;
  return {-kHalfSide + (col + 0.5) * cell, kHalfSide - (row + 0.5) * cell};
}

GridMaps make_empty_grid_maps(int num_grids, int resolution) {
  if (resolution <= 0) throw Error("grid maps: resolution must be positive, got " + std::to_string(resolution));
  if (num_grids < 0) throw Error("grid maps: negative grid count");
  GridMaps maps;
  maps.resolution = resolution;
  maps.num_grids = num_grids;
  const std::size_t cells = static_cast<std::size_t>(num_grids) * maps.cells_per_grid() * 3;
  maps.cell_vertices.assign(cells, -1);
  maps.cell_weights.assign(cells, 0.0f);
  maps.center_vertex.assign(static_cast<std::size_t>(num_grids), -1);
  return maps;
}

int rasterize_grid_cells(const PlanarMap& map, const VertexData<int>& mesh_vertex, const GridOptions& options,
                         std::span<std::int32_t> cell_vertices, std::span<float> cell_weights) {
  const int r = options.resolution;
  const std::size_t expected = static_cast<std::size_t>(r) * r * 3;
  if (cell_vertices.size() != expected || cell_weights.size() != expected)
    throw Error("grid cells: grid slices must hold R x R x 3 entries");
  std::fill(cell_vertices.begin(), cell_vertices.end(), -1);
  std::fill(cell_weights.begin(), cell_weights.end(), 0.0f);
  const double cell = 2.0 * kHalfSide / r;
  const double tol = options.inside_tolerance;
  int covered = 0;
  for (Eigen::Index f = 0; f < map.faces.rows(); ++f) {
    const int i0 = map.faces(f, 0), i1 = map.faces(f, 1), i2 = map.faces(f, 2);
    const Eigen::Vector2d& p0 = map.uv[i0];
    const Eigen::Vector2d& p1 = map.uv[i1];
    const Eigen::Vector2d& p2 = map.uv[i2];
    if (!p0.allFinite() || !p1.allFinite() || !p2.allFinite()) continue;
    const Eigen::Vector2d e1 = p1 - p0, e2 = p2 - p0;
    const double det = e1.x() * e2.y() - e1.y() * e2.x();
    if (!(std::abs(det) > 0.0)) continue;
    // Cells whose centres can fall inside the triangle's bounding box.
    const double xmin = std::min({p0.x(), p1.x(), p2.x()}), xmax = std::max({p0.x(), p1.x(), p2.x()});
    const double ymin = std::min({p0.y(), p1.y(), p2.y()}), ymax = std::max({p0.y(), p1.y(), p2.y()});
    const int c0 = std::max(0, static_cast<int>(std::floor((xmin + kHalfSide) / cell - 0.5)));
    const int c1 = std::min(r - 1, static_cast<int>(std::ceil((xmax + kHalfSide) / cell - 0.5)));
    const int r0 = std::max(0, static_cast<int>(std::floor((kHalfSide - ymax) / cell - 0.5)));
    const int r1 = std::min(r - 1, static_cast<int>(std::ceil((kHalfSide - ymin) / cell - 0.5)));
    for (int row = r0; row <= r1; ++row)
      for (int col = c0; col <= c1; ++col) {
        const std::size_t base = (static_cast<std::size_t>(row) * r + col) * 3;
        if (cell_vertices[base] >= 0) continue;  // a lower-index triangle has it
        const Eigen::Vector2d q = grid_cell_center(r, row, col) - p0;
        const double l1 = (q.x() * e2.y() - q.y() * e2.x()) / det;
        const double l2 = (e1.x() * q.y() - e1.y() * q.x()) / det;
        const double l0 = 1.0 - l1 - l2;
        if (l0 < -tol || l1 < -tol || l2 < -tol) continue;
        const double w0 = std::max(l0, 0.0), w1 = std::max(l1, 0.0), w2 = std::max(l2, 0.0);
        const double sum = w0 + w1 + w2;
        cell_vertices[base + 0] = mesh_vertex[i0];
        cell_vertices[base + 1] = mesh_vertex[i1];
        cell_vertices[base + 2] = mesh_vertex[i2];
        cell_weights[base + 0] = static_cast<float>(w0 / sum);
        cell_weights[base + 1] = static_cast<float>(w1 / sum);
        cell_weights[base + 2] = static_cast<float>(w2 / sum);
        ++covered;
      }
  }
  return covered;
}

}  // namespace patchseg
